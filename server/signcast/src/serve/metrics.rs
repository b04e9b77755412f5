//! A small Prometheus registry: request and error counters by route and code, active streams,
//! frames sent and skipped, and the synthesis-time and frame-lateness histograms. Lock-free on
//! the hot path (frames); requests take a short mutex.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// A histogram with fixed upper bounds (seconds).
#[derive(Debug)]
pub struct Histogram {
    bounds: &'static [f64],
    counts: Vec<AtomicU64>,
    count: AtomicU64,
    /// Sum in microseconds (an integer, so it can be atomic).
    sum_us: AtomicU64,
}

impl Histogram {
    fn new(bounds: &'static [f64]) -> Self {
        Self {
            bounds,
            counts: bounds.iter().map(|_| AtomicU64::new(0)).collect(),
            count: AtomicU64::new(0),
            sum_us: AtomicU64::new(0),
        }
    }

    pub fn observe(&self, seconds: f64) {
        let seconds = seconds.max(0.0);
        if let Some(c) = self
            .bounds
            .iter()
            .position(|&b| seconds <= b)
            .and_then(|i| self.counts.get(i))
        {
            c.fetch_add(1, Ordering::Relaxed);
        }
        self.count.fetch_add(1, Ordering::Relaxed);
        self.sum_us
            .fetch_add((seconds * 1e6) as u64, Ordering::Relaxed);
    }

    fn render(&self, name: &str, help: &str, out: &mut String) {
        let _ = writeln!(out, "# HELP {name} {help}\n# TYPE {name} histogram");
        let mut cumulative = 0;
        for (b, c) in self.bounds.iter().zip(&self.counts) {
            cumulative += c.load(Ordering::Relaxed);
            let _ = writeln!(out, "{name}_bucket{{le=\"{b}\"}} {cumulative}");
        }
        let count = self.count.load(Ordering::Relaxed);
        let _ = writeln!(out, "{name}_bucket{{le=\"+Inf\"}} {count}");
        let _ = writeln!(
            out,
            "{name}_sum {}\n{name}_count {count}",
            self.sum_us.load(Ordering::Relaxed) as f64 / 1e6
        );
    }
}

/// Every metric the service exports.
#[derive(Debug)]
pub struct Metrics {
    /// (transport, route, code) → count. Code is the HTTP status or gRPC code name.
    requests: Mutex<BTreeMap<(&'static str, String, String), u64>>,
    pub active_streams: AtomicU64,
    pub streams_started: AtomicU64,
    pub frames_sent: AtomicU64,
    pub frames_skipped: AtomicU64,
    pub lag_events: AtomicU64,
    pub synthesis_seconds: Histogram,
    pub frame_lateness_seconds: Histogram,
}

const SYNTH_BOUNDS: &[f64] = &[
    0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 5.0,
];
const LATENESS_BOUNDS: &[f64] = &[0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.5, 1.0];

impl Default for Metrics {
    fn default() -> Self {
        Self {
            requests: Mutex::new(BTreeMap::new()),
            active_streams: AtomicU64::new(0),
            streams_started: AtomicU64::new(0),
            frames_sent: AtomicU64::new(0),
            frames_skipped: AtomicU64::new(0),
            lag_events: AtomicU64::new(0),
            synthesis_seconds: Histogram::new(SYNTH_BOUNDS),
            frame_lateness_seconds: Histogram::new(LATENESS_BOUNDS),
        }
    }
}

impl Metrics {
    /// Count one finished request.
    pub fn request(&self, transport: &'static str, route: &str, code: &str) {
        if let Ok(mut map) = self.requests.lock() {
            *map.entry((transport, route.to_string(), code.to_string()))
                .or_insert(0) += 1;
        }
    }

    /// The Prometheus text exposition (format 0.0.4).
    pub fn render(&self) -> String {
        let mut out = String::with_capacity(4096);
        out.push_str(
            "# HELP signcast_requests_total Requests by transport, route and status code.\n",
        );
        out.push_str("# TYPE signcast_requests_total counter\n");
        let mut errors = BTreeMap::new();
        if let Ok(map) = self.requests.lock() {
            for ((transport, route, code), n) in map.iter() {
                let _ = writeln!(
                    out,
                    "signcast_requests_total{{transport=\"{transport}\",route=\"{}\",code=\"{}\"}} {n}",
                    escape(route),
                    escape(code)
                );
                let failed = match *transport {
                    "http" => !code.starts_with('2') && !code.starts_with('1'),
                    _ => code != "OK",
                };
                if failed {
                    *errors
                        .entry((*transport, route.clone(), code.clone()))
                        .or_insert(0) += n;
                }
            }
        }
        out.push_str(
            "# HELP signcast_errors_total Failed requests by transport, route and status code.\n",
        );
        out.push_str("# TYPE signcast_errors_total counter\n");
        for ((transport, route, code), n) in errors {
            let _ = writeln!(
                out,
                "signcast_errors_total{{transport=\"{transport}\",route=\"{}\",code=\"{}\"}} {n}",
                escape(&route),
                escape(&code)
            );
        }
        let gauge = |out: &mut String, name: &str, kind: &str, help: &str, v: &AtomicU64| {
            let _ = writeln!(
                out,
                "# HELP {name} {help}\n# TYPE {name} {kind}\n{name} {}",
                v.load(Ordering::Relaxed)
            );
        };
        gauge(
            &mut out,
            "signcast_active_streams",
            "gauge",
            "Streams running now.",
            &self.active_streams,
        );
        gauge(
            &mut out,
            "signcast_streams_total",
            "counter",
            "Streams started.",
            &self.streams_started,
        );
        gauge(
            &mut out,
            "signcast_frames_sent_total",
            "counter",
            "Frames handed to clients.",
            &self.frames_sent,
        );
        gauge(
            &mut out,
            "signcast_frames_skipped_total",
            "counter",
            "Paced frames dropped because the client was behind.",
            &self.frames_skipped,
        );
        gauge(
            &mut out,
            "signcast_lagging_total",
            "counter",
            "Times a paced client fell behind (lagging events).",
            &self.lag_events,
        );
        self.synthesis_seconds.render(
            "signcast_synthesis_seconds",
            "Time to turn one SiGML document into a clip.",
            &mut out,
        );
        self.frame_lateness_seconds.render(
            "signcast_frame_lateness_seconds",
            "How long after its wall-clock due time a paced frame was queued.",
            &mut out,
        );
        out
    }
}

fn escape(v: &str) -> String {
    v.replace('\\', "\\\\")
        .replace('"', "\\\"")
        .replace('\n', "\\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_counters_errors_and_cumulative_buckets() {
        let m = Metrics::default();
        m.request("http", "/v1/animate", "200");
        m.request("http", "/v1/animate", "200");
        m.request("http", "/v1/animate", "400");
        m.request("grpc", "Animate", "NotFound");
        m.synthesis_seconds.observe(0.003);
        m.synthesis_seconds.observe(0.2);
        let text = m.render();
        assert!(text.contains(
            "signcast_requests_total{transport=\"http\",route=\"/v1/animate\",code=\"200\"} 2"
        ));
        assert!(text.contains(
            "signcast_errors_total{transport=\"http\",route=\"/v1/animate\",code=\"400\"} 1"
        ));
        assert!(text.contains(
            "signcast_errors_total{transport=\"grpc\",route=\"Animate\",code=\"NotFound\"} 1"
        ));
        assert!(!text.contains(
            "signcast_errors_total{transport=\"http\",route=\"/v1/animate\",code=\"200\"}"
        ));
        assert!(text.contains("signcast_synthesis_seconds_bucket{le=\"0.005\"} 1"));
        assert!(text.contains("signcast_synthesis_seconds_bucket{le=\"0.25\"} 2"));
        assert!(text.contains("signcast_synthesis_seconds_count 2"));
    }
}
