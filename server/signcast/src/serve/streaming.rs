//! One stream = one spawned task feeding a bounded channel. The task owns the playback
//! clock: in paced mode a frame is due at `start + t / speed` of wall-clock time and is offered
//! to the channel without waiting (a full channel means the client is behind: the frame is
//! skipped and a `lagging` event queued, or the stream ends, by option); in burst mode frames
//! go as fast as the client drains the channel. Either way only this task waits on its client,
//! so a stalled client never holds up the server or the other streams.

use std::collections::VecDeque;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Duration;

use signcast_clip::Clip;
use signcast_proto::v1::{self, stream_event::Event};
use tokio::sync::{OwnedSemaphorePermit, mpsc, watch};
use tokio::time::Instant;

use super::errors::ApiError;
use super::metrics::Metrics;
use super::wire::{self, Ahead, Plan, Synthesized};

/// Events a stream may hold unread before a paced client counts as lagging (about 0.6 s at
/// 25 fps).
pub const PACED_QUEUE: usize = 16;
/// Batches a burst stream may hold unread.
pub const BURST_QUEUE: usize = 4;
/// How long a final `end` event may wait for a full queue.
const END_TIMEOUT: Duration = Duration::from_secs(1);
/// How late a paced frame may be and still be sent rather than skipped (wall-clock time).
const LATE_TOLERANCE: Duration = Duration::from_millis(100);

/// Lifecycle of the whole server, watched by every stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Running,
    /// Stop taking new work; streams finish what is queued.
    Draining,
    /// The grace period is over: end now.
    Stop,
}

/// Validated stream options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    pub mode: v1::Mode,
    pub fps: f32,
    pub speed: f32,
    pub on_lag: v1::LagPolicy,
    pub batch: usize,
}

impl Options {
    pub fn from_proto(o: Option<&v1::StreamOptions>) -> Result<Self, ApiError> {
        let d = v1::StreamOptions::default();
        let o = o.unwrap_or(&d);
        let mode = v1::Mode::try_from(o.mode)
            .map_err(|_| ApiError::invalid(format!("unknown mode {}", o.mode)))?;
        let on_lag = v1::LagPolicy::try_from(o.on_lag)
            .map_err(|_| ApiError::invalid(format!("unknown on_lag {}", o.on_lag)))?;
        Ok(Self {
            mode,
            fps: check_fps(o.fps)?,
            speed: check_speed(o.speed)?,
            on_lag,
            batch: match o.batch {
                0 => 25,
                n => (n as usize).min(1000),
            },
        })
    }
}

/// Frames per second: 0 means 25; otherwise within (0, 240].
pub fn check_fps(fps: f32) -> Result<f32, ApiError> {
    if fps == 0.0 {
        Ok(25.0)
    } else if fps.is_finite() && fps > 0.0 && fps <= 240.0 {
        Ok(fps)
    } else {
        Err(ApiError::invalid(format!(
            "fps must be within (0, 240], got {fps}"
        )))
    }
}

/// Playback speed: 0 means 1; otherwise within [1/16, 16].
pub fn check_speed(speed: f32) -> Result<f32, ApiError> {
    if speed == 0.0 {
        Ok(1.0)
    } else if speed.is_finite() && (0.0625..=16.0).contains(&speed) {
        Ok(speed)
    } else {
        Err(ApiError::invalid(format!(
            "speed must be within [0.0625, 16], got {speed}"
        )))
    }
}

/// What a session tells its stream task.
#[derive(Debug)]
pub enum Control {
    Enqueue(Synthesized),
    /// A command failed (e.g. bad SiGML): report it in order, carry on.
    Error(ApiError),
    Interrupt,
    Pause,
    Resume,
    Seek(f32),
    Speed(f32),
}

/// Holds a stream slot; frees it and updates the gauge when the stream task ends.
#[derive(Debug)]
pub struct Slot {
    _permit: OwnedSemaphorePermit,
    metrics: Arc<Metrics>,
}

impl Slot {
    pub fn new(permit: OwnedSemaphorePermit, metrics: Arc<Metrics>) -> Self {
        metrics.active_streams.fetch_add(1, Ordering::Relaxed);
        metrics.streams_started.fetch_add(1, Ordering::Relaxed);
        Self {
            _permit: permit,
            metrics,
        }
    }
}

impl Drop for Slot {
    fn drop(&mut self) {
        self.metrics.active_streams.fetch_sub(1, Ordering::Relaxed);
    }
}

/// Everything a stream task needs.
#[derive(Debug)]
pub struct Spec {
    pub header: v1::StreamHeader,
    pub options: Options,
    pub clips: Vec<Synthesized>,
    /// End with `completed` once nothing is playing or queued (and no control is open).
    pub close_when_idle: bool,
    pub metrics: Arc<Metrics>,
    pub phase: watch::Receiver<Phase>,
    pub slot: Slot,
}

/// Start a stream task; returns the receiving end of its bounded event queue.
pub fn spawn(
    spec: Spec,
    control: Option<mpsc::Receiver<Control>>,
) -> mpsc::Receiver<v1::StreamEvent> {
    let cap = match spec.options.mode {
        v1::Mode::Paced => PACED_QUEUE,
        v1::Mode::Burst => BURST_QUEUE,
    };
    let (tx, rx) = mpsc::channel(cap);
    tokio::spawn(async move {
        let mut task = Task::new(spec, tx);
        let reason = task.run(control).await;
        task.finish(reason).await;
    });
    rx
}

/// A clip being played.
struct Playing {
    clip_no: u32,
    plan: Plan,
    next: usize,
    /// Signs whose start/end marks have gone out.
    started: usize,
    ended: usize,
    key_sent: bool,
    /// Clip time of the next sign mark due (start or end); marks are not looked at before.
    next_mark: f32,
    ahead: Ahead,
}

/// The playback clock: clip time = base_time + (now - base_instant) × speed. Kept in f64 so
/// that due instants do not drift with stream length.
#[derive(Clone, Copy)]
struct Clock {
    base_instant: Instant,
    base_time: f64,
    speed: f64,
}

impl Clock {
    fn time(&self, now: Instant) -> f64 {
        self.base_time
            + now
                .saturating_duration_since(self.base_instant)
                .as_secs_f64()
                * self.speed
    }

    /// The instant clip time `t` is reached.
    fn instant(&self, t: f64) -> Instant {
        let wall = ((t - self.base_time) / self.speed).max(0.0);
        self.base_instant + Duration::from_secs_f64(wall)
    }

    fn rebase(&mut self, now: Instant, t: f64) {
        self.base_instant = now;
        self.base_time = t;
    }
}

/// Clip time of frame `index` in f64, for the clock.
fn frame_time(plan: &Plan, index: usize) -> f64 {
    index as f64 / f64::from(plan.fps)
}

/// What woke the stream task.
enum Wake {
    Phase,
    Stop,
    Command(Option<Control>),
    Closed,
    Permit(mpsc::OwnedPermit<v1::StreamEvent>),
    Tick,
}

struct Task {
    out: mpsc::Sender<v1::StreamEvent>,
    options: Options,
    header: Option<v1::StreamHeader>,
    queue: VecDeque<Synthesized>,
    playing: Option<Playing>,
    clock: Clock,
    paused: bool,
    close_when_idle: bool,
    clips_started: u32,
    pending: VecDeque<v1::StreamEvent>,
    frames_sent: u64,
    frames_skipped: u64,
    lagging: bool,
    metrics: Arc<Metrics>,
    phase: watch::Receiver<Phase>,
    _slot: Slot,
}

fn event(e: Event) -> v1::StreamEvent {
    v1::StreamEvent { event: Some(e) }
}

impl Task {
    fn new(spec: Spec, out: mpsc::Sender<v1::StreamEvent>) -> Self {
        Self {
            out,
            options: spec.options,
            header: Some(spec.header),
            queue: spec.clips.into(),
            playing: None,
            clock: Clock {
                base_instant: Instant::now(),
                base_time: 0.0,
                speed: f64::from(spec.options.speed),
            },
            paused: false,
            close_when_idle: spec.close_when_idle,
            clips_started: 0,
            pending: VecDeque::new(),
            frames_sent: 0,
            frames_skipped: 0,
            lagging: false,
            metrics: spec.metrics,
            phase: spec.phase,
            _slot: spec.slot,
        }
    }

    fn paced(&self) -> bool {
        self.options.mode == v1::Mode::Paced
    }

    /// Play until the stream is over; returns why.
    async fn run(&mut self, mut control: Option<mpsc::Receiver<Control>>) -> v1::end::Reason {
        use v1::end::Reason;
        if let Some(h) = self.header.take() {
            self.pending.push_back(event(Event::Header(h)));
        }
        loop {
            let phase = *self.phase.borrow();
            if phase == Phase::Stop {
                return Reason::Shutdown;
            }
            if self.playing.is_none() {
                if let Some(clip) = self.queue.pop_front() {
                    self.start_clip(clip);
                } else if self.pending.is_empty() {
                    if self.close_when_idle {
                        return Reason::Completed;
                    }
                    if phase == Phase::Draining {
                        return Reason::Shutdown;
                    }
                }
            }
            // Work that is ready now: events to flush, or the next burst batch.
            let burst_ready = !self.paced() && !self.paused && self.playing.is_some();
            let has_pending = !self.pending.is_empty();
            let due = match (&self.playing, self.paused, self.paced()) {
                (Some(p), false, true) => Some(self.clock.instant(frame_time(&p.plan, p.next))),
                _ => None,
            };
            let far = Instant::now() + Duration::from_secs(3600);
            let wake = {
                let want_permit = (has_pending || burst_ready) && (!self.paced() || due.is_none());
                let out = &self.out;
                let phase = &mut self.phase;
                tokio::select! {
                    biased;
                    changed = phase.changed() => match changed {
                        Ok(()) => Wake::Phase,
                        Err(_) => Wake::Stop,
                    },
                    cmd = recv(&mut control), if control.is_some() => Wake::Command(cmd),
                    _ = out.closed() => Wake::Closed,
                    permit = out.clone().reserve_owned(), if want_permit => match permit {
                        Ok(p) => Wake::Permit(p),
                        Err(_) => Wake::Closed,
                    },
                    _ = tokio::time::sleep_until(due.unwrap_or(far)), if due.is_some() => Wake::Tick,
                }
            };
            match wake {
                Wake::Phase => {
                    if *self.phase.borrow() == Phase::Stop {
                        return Reason::Shutdown;
                    }
                }
                Wake::Stop => return Reason::Shutdown,
                Wake::Command(Some(c)) => self.command(c),
                Wake::Command(None) => {
                    // The client will send no more commands: finish what is queued.
                    control = None;
                    self.close_when_idle = true;
                }
                Wake::Closed => return Reason::Closed,
                Wake::Permit(permit) => {
                    if self.pending.is_empty() {
                        self.burst_step();
                    }
                    if let Some(ev) = self.pending.pop_front() {
                        permit.send(ev);
                    }
                }
                Wake::Tick => {
                    if let Some(reason) = self.paced_step() {
                        return reason;
                    }
                }
            }
        }
    }

    fn start_clip(&mut self, clip: Synthesized) {
        let plan = Plan::new(clip, self.options.fps);
        let clip_no = self.clips_started;
        self.clips_started += 1;
        self.pending
            .push_back(event(Event::ClipStart(plan.clip_start(clip_no))));
        self.clock.rebase(Instant::now(), 0.0);
        self.playing = Some(Playing {
            clip_no,
            plan,
            next: 0,
            started: 0,
            ended: 0,
            key_sent: false,
            next_mark: f32::NEG_INFINITY,
            ahead: Ahead::default(),
        });
    }

    /// Sign marks due by clip time `t`, in time order.
    fn marks_until(&mut self, t: f32, all: bool) {
        let Some(p) = self.playing.as_mut() else {
            return;
        };
        if !all && t < p.next_mark {
            return;
        }
        let signs = &p.plan.clip.signs;
        loop {
            let next_start = signs.get(p.started).filter(|s| all || s.start <= t);
            let next_end = signs
                .get(p.ended)
                .filter(|s| (all || s.end <= t) && p.ended < p.started);
            let (kind, i) = match (next_start, next_end) {
                (_, Some(e)) if next_start.is_none_or(|s| e.end <= s.start) => {
                    (v1::sign_mark::Kind::End, p.ended)
                }
                (Some(_), _) => (v1::sign_mark::Kind::Start, p.started),
                (None, None) => break,
                (None, Some(_)) => (v1::sign_mark::Kind::End, p.ended),
            };
            let Some(s) = signs.get(i) else { break };
            let time = if kind == v1::sign_mark::Kind::Start {
                s.start
            } else {
                s.end
            };
            self.pending.push_back(event(Event::Sign(v1::SignMark {
                kind: kind as i32,
                clip: p.clip_no,
                sign: u32::try_from(i).unwrap_or(u32::MAX),
                gloss: s.gloss.clone(),
                time,
            })));
            if kind == v1::sign_mark::Kind::Start {
                p.started += 1;
            } else {
                p.ended += 1;
            }
        }
        let next_start = signs.get(p.started).map_or(f32::INFINITY, |s| s.start);
        let next_end = signs
            .get(p.ended)
            .filter(|_| p.ended < p.started)
            .map_or(f32::INFINITY, |s| s.end);
        p.next_mark = next_start.min(next_end);
    }

    /// End marks for the signs that have started and not ended.
    fn close_open_signs(&mut self) {
        let Some(p) = self.playing.as_mut() else {
            return;
        };
        while p.ended < p.started {
            let Some(s) = p.plan.clip.signs.get(p.ended) else {
                break;
            };
            self.pending.push_back(event(Event::Sign(v1::SignMark {
                kind: v1::sign_mark::Kind::End as i32,
                clip: p.clip_no,
                sign: u32::try_from(p.ended).unwrap_or(u32::MAX),
                gloss: s.gloss.clone(),
                time: s.end,
            })));
            p.ended += 1;
        }
    }

    /// Close the current clip: remaining sign ends, then the next clip.
    fn end_clip(&mut self) {
        self.marks_until(f32::INFINITY, true);
        self.playing = None;
    }

    /// Burst: the next batch of frames (with the sign marks before them) into `pending`.
    fn burst_step(&mut self) {
        let batch = self.options.batch.max(1);
        let mut frames = Vec::with_capacity(batch);
        while frames.len() < batch {
            let Some(p) = self.playing.as_ref() else {
                break;
            };
            if p.next >= p.plan.frame_count {
                break;
            }
            let t = p.plan.time(p.next);
            let before = self.pending.len();
            self.marks_until(t, false);
            if self.pending.len() > before && !frames.is_empty() {
                // Keep marks in order with frames: send what we have first.
                let marks: Vec<_> = self.pending.drain(before..).collect();
                self.pending.push_back(event(Event::Frames(v1::FrameBatch {
                    frames: std::mem::take(&mut frames),
                })));
                self.pending.extend(marks);
            }
            let Some(p) = self.playing.as_mut() else {
                break;
            };
            let key = !p.key_sent;
            frames.push(p.plan.next_frame(p.clip_no, p.next, key, &mut p.ahead));
            p.key_sent = true;
            p.next += 1;
            self.frames_sent += 1;
            self.metrics.frames_sent.fetch_add(1, Ordering::Relaxed);
        }
        if !frames.is_empty() {
            self.pending
                .push_back(event(Event::Frames(v1::FrameBatch { frames })));
        }
        if self
            .playing
            .as_ref()
            .is_some_and(|p| p.next >= p.plan.frame_count)
        {
            self.end_clip();
        }
    }

    /// Paced: the frame now due, offered without waiting. Returns a reason to end the stream.
    fn paced_step(&mut self) -> Option<v1::end::Reason> {
        let now = Instant::now();
        let p = self.playing.as_mut()?;
        if p.next >= p.plan.frame_count {
            self.end_clip();
            return None;
        }
        // If this task woke late, frames more than LATE_TOLERANCE past their time are dropped
        // so the stream keeps wall-clock time; a frame only a little late is still sent (the
        // next ones follow at once and catch up), since players buffer against jitter.
        let t_now = self.clock.time(now) - LATE_TOLERANCE.as_secs_f64() * self.clock.speed;
        let latest = ((t_now * f64::from(p.plan.fps) + 1e-6).floor().max(0.0) as usize)
            .min(p.plan.frame_count - 1);
        let index = latest.max(p.next);
        let overdue = index - p.next;
        let due_at = self.clock.instant(frame_time(&p.plan, index));
        self.metrics
            .frame_lateness_seconds
            .observe(now.saturating_duration_since(due_at).as_secs_f64());
        let t = p.plan.time(index);
        p.next = index + 1;
        self.marks_until(t, false);
        let p = self.playing.as_mut()?;
        let key = !p.key_sent;
        let frame = p.plan.next_frame(p.clip_no, index, key, &mut p.ahead);
        let clip_no = p.clip_no;
        let finished = p.next >= p.plan.frame_count;
        let mut skipped = overdue as u64;

        // Events first, in order; the frame only if all of them fit.
        while let Some(ev) = self.pending.pop_front() {
            match self.out.try_send(ev) {
                Ok(()) => {}
                Err(mpsc::error::TrySendError::Full(ev)) => {
                    self.pending.push_front(ev);
                    break;
                }
                Err(mpsc::error::TrySendError::Closed(_)) => return Some(v1::end::Reason::Closed),
            }
        }
        let sent = self.pending.is_empty()
            && match self.out.try_send(event(Event::Frames(v1::FrameBatch {
                frames: vec![frame],
            }))) {
                Ok(()) => true,
                Err(mpsc::error::TrySendError::Full(_)) => false,
                Err(mpsc::error::TrySendError::Closed(_)) => return Some(v1::end::Reason::Closed),
            };
        if sent {
            self.frames_sent += 1;
            self.metrics.frames_sent.fetch_add(1, Ordering::Relaxed);
            if let Some(p) = self.playing.as_mut() {
                p.key_sent = true;
            }
            self.lagging = false;
        } else {
            skipped += 1;
        }
        if skipped > 0 {
            self.frames_skipped += skipped;
            self.metrics
                .frames_skipped
                .fetch_add(skipped, Ordering::Relaxed);
        }
        if !sent && !self.lagging {
            self.lagging = true;
            self.metrics.lag_events.fetch_add(1, Ordering::Relaxed);
            self.pending.push_back(event(Event::Lagging(v1::Lagging {
                clip: clip_no,
                skipped: u32::try_from(self.frames_skipped).unwrap_or(u32::MAX),
                resume_at: u32::try_from(index + 1).unwrap_or(u32::MAX),
            })));
            if self.options.on_lag == v1::LagPolicy::End {
                return Some(v1::end::Reason::Lagging);
            }
        }
        if finished {
            self.end_clip();
        }
        None
    }

    fn state_event(&mut self) {
        let state = v1::State {
            paused: self.paused,
            speed: self.clock.speed as f32,
            queued: u32::try_from(self.queue.len()).unwrap_or(u32::MAX),
        };
        self.pending.push_back(event(Event::State(state)));
    }

    fn command(&mut self, c: Control) {
        let now = Instant::now();
        match c {
            Control::Enqueue(clip) => {
                self.queue.push_back(clip);
                self.state_event();
            }
            Control::Error(e) => self.pending.push_back(event(Event::Error(e.to_proto()))),
            Control::Interrupt => {
                self.queue.clear();
                if self.playing.is_some() {
                    self.end_clip();
                }
                self.state_event();
            }
            Control::Pause => {
                if !self.paused {
                    let t = self.clock.time(now);
                    self.clock.rebase(now, t);
                    self.paused = true;
                }
                self.state_event();
            }
            Control::Resume => {
                if self.paused {
                    let t = self.clock.base_time;
                    self.clock.rebase(now, t);
                    self.paused = false;
                }
                self.state_event();
            }
            Control::Seek(t) => {
                if let Some(p) = self.playing.as_ref() {
                    // The sign playing now ends here; marks between the old and the new
                    // position are not replayed.
                    let t = t.clamp(0.0, p.plan.clip.duration);
                    let next =
                        ((t * p.plan.fps - 1e-3).ceil().max(0.0) as usize).min(p.plan.frame_count);
                    let t = p.plan.time(next);
                    self.close_open_signs();
                    if let Some(p) = self.playing.as_mut() {
                        p.next = next;
                        // Signs over by then stay silent; the one playing at the new position
                        // gets its start mark with the next frame.
                        let over = p.plan.clip.signs.partition_point(|s| s.end <= t);
                        p.started = over;
                        p.ended = over;
                        p.next_mark = f32::NEG_INFINITY;
                    }
                    self.clock.rebase(now, f64::from(t));
                }
                self.state_event();
            }
            Control::Speed(s) => {
                let t = if self.paused {
                    self.clock.base_time
                } else {
                    self.clock.time(now)
                };
                self.clock.rebase(now, t);
                self.clock.speed = f64::from(s);
                self.state_event();
            }
        }
    }

    /// Flush what is pending (briefly) and send the `end` event.
    async fn finish(&mut self, reason: v1::end::Reason) {
        if reason == v1::end::Reason::Closed {
            return;
        }
        let end = event(Event::End(v1::End {
            reason: reason as i32,
            frames_sent: self.frames_sent,
            frames_skipped: self.frames_skipped,
        }));
        self.pending.push_back(end);
        let out = self.out.clone();
        let pending = std::mem::take(&mut self.pending);
        let _ = tokio::time::timeout(END_TIMEOUT, async move {
            for ev in pending {
                if out.send(ev).await.is_err() {
                    break;
                }
            }
        })
        .await;
    }
}

async fn recv(control: &mut Option<mpsc::Receiver<Control>>) -> Option<Control> {
    match control {
        Some(rx) => rx.recv().await,
        None => std::future::pending().await,
    }
}

/// The header for a stream of `avatar`'s clips (bone and morph order of its rig).
pub fn header_for(avatar: &super::registry::AvatarEntry, options: &Options) -> v1::StreamHeader {
    let template = Clip {
        bones: Vec::new(),
        morphs: Vec::new(),
        signs: Vec::new(),
        duration: 0.0,
    };
    let mut h = wire::header(
        &avatar.name,
        &template,
        options.fps,
        options.speed,
        options.mode,
    );
    h.bones = avatar.bones.iter().map(|b| b.name.clone()).collect();
    h.morphs = avatar.morphs.clone();
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Quat, Vec3};
    use signcast_clip::{BoneTrack, Curve, SignSpan};
    use tokio::sync::Semaphore;

    fn clip(seconds: f32) -> Arc<Clip> {
        Arc::new(Clip {
            bones: vec![
                BoneTrack {
                    bone: "ROOT".into(),
                    rest_translation: Vec3::ZERO,
                    rotation: Curve::constant(Quat::IDENTITY),
                },
                BoneTrack {
                    bone: "RWRI".into(),
                    rest_translation: Vec3::Y,
                    rotation: Curve::new(
                        vec![0.0, seconds],
                        vec![Quat::IDENTITY, Quat::from_rotation_x(1.0)],
                    )
                    .unwrap(),
                },
            ],
            morphs: Vec::new(),
            signs: vec![
                SignSpan {
                    gloss: "a".into(),
                    start: 0.0,
                    end: seconds / 2.0,
                },
                SignSpan {
                    gloss: "b".into(),
                    start: seconds / 2.0,
                    end: seconds,
                },
            ],
            duration: seconds,
        })
    }

    fn spec(
        mode: v1::Mode,
        on_lag: v1::LagPolicy,
        clips: Vec<Arc<Clip>>,
    ) -> (Spec, watch::Sender<Phase>, Arc<Metrics>) {
        let metrics = Arc::new(Metrics::default());
        let (phase_tx, phase) = watch::channel(Phase::Running);
        let permit = Arc::new(Semaphore::new(1)).try_acquire_owned().unwrap();
        let options = Options {
            mode,
            fps: 25.0,
            speed: 1.0,
            on_lag,
            batch: 10,
        };
        let spec = Spec {
            header: v1::StreamHeader::default(),
            options,
            clips: clips.into_iter().map(Synthesized::from).collect(),
            close_when_idle: true,
            metrics: metrics.clone(),
            phase,
            slot: Slot::new(permit, metrics.clone()),
        };
        (spec, phase_tx, metrics)
    }

    async fn all(mut rx: mpsc::Receiver<v1::StreamEvent>) -> Vec<Event> {
        let mut out = Vec::new();
        while let Some(ev) = rx.recv().await {
            out.push(ev.event.unwrap());
        }
        out
    }

    #[tokio::test]
    async fn burst_sends_every_frame_with_marks_in_order() {
        let (spec, _phase, metrics) = spec(
            v1::Mode::Burst,
            v1::LagPolicy::Skip,
            vec![clip(1.0), clip(0.4)],
        );
        let events = all(spawn(spec, None)).await;
        let mut frames = Vec::new();
        let mut marks = Vec::new();
        let mut clips = 0;
        for e in &events {
            match e {
                Event::ClipStart(_) => clips += 1,
                Event::Frames(b) => frames.extend(
                    b.frames
                        .iter()
                        .map(|f| (f.clip, f.index, f.key, f.rotations.len())),
                ),
                Event::Sign(m) => marks.push((m.clip, m.kind, m.sign, frames.len())),
                _ => {}
            }
        }
        assert!(matches!(events.first(), Some(Event::Header(_))));
        assert!(
            matches!(events.last(), Some(Event::End(e)) if e.reason == v1::end::Reason::Completed as i32 && e.frames_sent == 35)
        );
        assert_eq!(clips, 2);
        assert_eq!(frames.len(), 25 + 10);
        // Every clip starts with a key frame of all bones, then only the moving one.
        assert_eq!(frames[0], (0, 0, true, 2));
        assert_eq!(frames[1], (0, 1, false, 1));
        assert_eq!(frames[25], (1, 0, true, 2));
        // Sign b of clip 0 starts just before frame 13 (t = 0.52 ≥ 0.5) is sent.
        let (s, e) = (
            v1::sign_mark::Kind::Start as i32,
            v1::sign_mark::Kind::End as i32,
        );
        assert_eq!(
            &marks[..4],
            &[(0, s, 0, 0), (0, e, 0, 13), (0, s, 1, 13), (0, e, 1, 25)]
        );
        assert_eq!(
            metrics.active_streams.load(Ordering::Relaxed),
            0,
            "the slot is released"
        );
    }

    #[tokio::test]
    async fn paced_client_that_stops_reading_lags_and_ends_by_option() {
        let (spec, _phase, metrics) = spec(v1::Mode::Paced, v1::LagPolicy::End, vec![clip(10.0)]);
        let mut rx = spawn(spec, None);
        // Read nothing for longer than the queue lasts at 25 fps.
        tokio::time::sleep(Duration::from_millis(1200)).await;
        let mut events = Vec::new();
        while let Some(ev) = rx.recv().await {
            events.push(ev.event.unwrap());
        }
        let frames: usize = events
            .iter()
            .map(|e| {
                if let Event::Frames(b) = e {
                    b.frames.len()
                } else {
                    0
                }
            })
            .sum();
        assert!(frames < PACED_QUEUE, "{frames} frames queued");
        assert!(events.iter().any(|e| matches!(e, Event::Lagging(_))));
        let Some(Event::End(end)) = events.last() else {
            panic!("{events:?}")
        };
        assert_eq!(end.reason, v1::end::Reason::Lagging as i32);
        assert!(end.frames_skipped > 0);
        assert_eq!(metrics.lag_events.load(Ordering::Relaxed), 1);
    }

    /// A client that reads as frames come keeps up: never told it lags, every frame accounted
    /// for, and no frame sent before its wall-clock time (a burst would fail that at once).
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn paced_client_that_reads_keeps_up_and_frames_keep_wall_clock_time() {
        for speed in [1.0f32, 2.0] {
            let (mut spec, _phase, metrics) =
                spec(v1::Mode::Paced, v1::LagPolicy::End, vec![clip(1.0)]);
            spec.options.speed = speed;
            let started = Instant::now();
            let mut rx = spawn(spec, None);
            let mut frames = Vec::new();
            let mut events = Vec::new();
            while let Some(ev) = rx.recv().await {
                let at = Instant::now();
                let e = ev.event.unwrap();
                if let Event::Frames(b) = &e {
                    frames.extend(b.frames.iter().map(|f| (f.index, at)));
                }
                events.push(e);
            }
            assert!(
                !events.iter().any(|e| matches!(e, Event::Lagging(_))),
                "speed {speed}: a reading client was told it lags"
            );
            let Some(Event::End(end)) = events.last() else {
                panic!("speed {speed}: {events:?}")
            };
            assert_eq!(end.reason, v1::end::Reason::Completed as i32);
            assert_eq!(end.frames_sent as usize, frames.len());
            assert_eq!(end.frames_sent + end.frames_skipped, 25, "speed {speed}");
            assert_eq!(metrics.lag_events.load(Ordering::Relaxed), 0);
            let rate = 25.0 * f64::from(speed);
            for &(i, at) in &frames {
                // Due at the stream's start (after `started`) + i / rate.
                let due = Duration::from_secs_f64(f64::from(i) / rate);
                assert!(
                    at.duration_since(started) >= due,
                    "speed {speed}: frame {i} came {:?} after the start, before its time {due:?}",
                    at.duration_since(started)
                );
            }
        }
    }

    #[tokio::test]
    async fn paced_skip_policy_goes_on_after_the_client_catches_up() {
        let (spec, _phase, _) = spec(v1::Mode::Paced, v1::LagPolicy::Skip, vec![clip(1.6)]);
        let mut rx = spawn(spec, None);
        tokio::time::sleep(Duration::from_millis(1000)).await;
        let events = {
            let mut v = Vec::new();
            while let Some(ev) = rx.recv().await {
                v.push(ev.event.unwrap());
            }
            v
        };
        let indices: Vec<u32> = events
            .iter()
            .filter_map(|e| {
                if let Event::Frames(b) = e {
                    Some(b.frames[0].index)
                } else {
                    None
                }
            })
            .collect();
        let lag = events
            .iter()
            .position(|e| matches!(e, Event::Lagging(_)))
            .unwrap();
        // Frames resume after the lagging event, skipping the ones that were due meanwhile.
        assert!(indices.windows(2).any(|w| w[1] > w[0] + 1), "{indices:?}");
        assert_eq!(indices.last(), Some(&39));
        assert!(
            events[lag + 1..]
                .iter()
                .any(|e| matches!(e, Event::Frames(_)))
        );
        let Some(Event::End(end)) = events.last() else {
            panic!()
        };
        assert_eq!(end.reason, v1::end::Reason::Completed as i32);
        assert_eq!(end.frames_sent + end.frames_skipped, 40);
    }

    #[tokio::test]
    async fn stop_phase_ends_a_stream_at_once() {
        let (spec, phase, _) = spec(v1::Mode::Paced, v1::LagPolicy::Skip, vec![clip(30.0)]);
        let rx = spawn(spec, None);
        tokio::time::sleep(Duration::from_millis(100)).await;
        phase.send(Phase::Stop).unwrap();
        let events = tokio::time::timeout(Duration::from_secs(2), all(rx))
            .await
            .unwrap();
        let Some(Event::End(end)) = events.last() else {
            panic!()
        };
        assert_eq!(end.reason, v1::end::Reason::Shutdown as i32);
    }

    #[test]
    fn options_are_checked() {
        assert!(
            Options::from_proto(Some(&v1::StreamOptions {
                fps: 0.0,
                ..Default::default()
            }))
            .is_ok_and(|o| o.fps == 25.0)
        );
        assert!(
            Options::from_proto(Some(&v1::StreamOptions {
                fps: 1000.0,
                ..Default::default()
            }))
            .is_err()
        );
        assert!(
            Options::from_proto(Some(&v1::StreamOptions {
                speed: -1.0,
                ..Default::default()
            }))
            .is_err()
        );
        assert!(
            Options::from_proto(Some(&v1::StreamOptions {
                mode: 7,
                ..Default::default()
            }))
            .is_err()
        );
    }
}
