//! A playback clock with a jitter buffer: frames arrive in bursts and late; the player shows
//! them at a steady rate, `delay` seconds behind the first one, so short network stalls do not
//! show. Pure logic: the caller passes the wall-clock time, which makes it testable.

use std::collections::VecDeque;

use crate::stream::{PoseFrame, SignEvent};

/// What the player should show now.
#[derive(Debug, Clone, PartialEq)]
pub enum Due {
    /// Nothing new to show (buffering, or the current frame still holds).
    Wait,
    /// Show this frame; `dropped` older frames were passed over since the last one.
    Frame { frame: PoseFrame, dropped: usize },
}

/// Buffers frames and sign events on the stream timeline and releases them by a clock.
#[derive(Debug)]
pub struct Playback {
    delay: f64,
    speed: f64,
    frames: VecDeque<PoseFrame>,
    signs: VecDeque<SignEvent>,
    /// (wall time, timeline time) at which the clock started or was last re-anchored.
    anchor: Option<(f64, f64)>,
    ended: bool,
    underruns: usize,
}

impl Playback {
    /// `delay`: seconds of frames to buffer before the clock starts (e.g. 0.2); `speed`: 1 is
    /// real time.
    pub fn new(delay: f64, speed: f64) -> Self {
        let speed = if speed.is_finite() && speed > 0.0 {
            speed
        } else {
            1.0
        };
        Playback {
            delay: delay.max(0.0),
            speed,
            frames: VecDeque::new(),
            signs: VecDeque::new(),
            anchor: None,
            ended: false,
            underruns: 0,
        }
    }

    /// Add a decoded frame (frames arrive in timeline order).
    pub fn push_frame(&mut self, f: PoseFrame) {
        self.frames.push_back(f);
    }

    /// Add a sign mark, released when the clock passes it.
    pub fn push_sign(&mut self, s: SignEvent) {
        self.signs.push_back(s);
    }

    /// No more frames will come: start playing even if less than `delay` is buffered.
    pub fn end_of_stream(&mut self) {
        self.ended = true;
    }

    /// Seconds of frames buffered ahead of the oldest one.
    pub fn buffered(&self) -> f64 {
        match (self.frames.front(), self.frames.back()) {
            (Some(a), Some(b)) => b.timeline - a.timeline,
            _ => 0.0,
        }
    }

    /// The clock's timeline time at wall time `now`, once started.
    pub fn clock(&self, now: f64) -> Option<f64> {
        self.anchor.map(|(wall, t)| t + (now - wall) * self.speed)
    }

    /// Times the buffer ran dry while playing (the clock then waits for data).
    pub fn underruns(&self) -> usize {
        self.underruns
    }

    /// Whether every frame has been shown and no more will come.
    pub fn finished(&self) -> bool {
        self.ended && self.frames.is_empty()
    }

    /// The frame to show at wall time `now`: the latest one whose time has come.
    pub fn poll(&mut self, now: f64) -> Due {
        if self.anchor.is_none() {
            let ready = self.ended || self.buffered() >= self.delay;
            match self.frames.front() {
                Some(first) if ready => self.anchor = Some((now, first.timeline)),
                _ => return Due::Wait,
            }
        }
        let Some(clock) = self.clock(now) else {
            return Due::Wait;
        };
        let mut shown = None;
        let mut dropped = 0;
        while self
            .frames
            .front()
            .is_some_and(|f| f.timeline <= clock + 1e-9)
        {
            if shown.is_some() {
                dropped += 1;
            }
            shown = self.frames.pop_front();
        }
        if self.frames.is_empty() && !self.ended && shown.is_some() {
            // Ran dry: hold the clock where the data ends, and re-buffer.
            self.underruns += 1;
            self.anchor = None;
        }
        match shown {
            Some(frame) => Due::Frame { frame, dropped },
            None => Due::Wait,
        }
    }

    /// Sign events whose time has come by wall time `now`.
    pub fn due_signs(&mut self, now: f64) -> Vec<SignEvent> {
        let Some(clock) = self
            .clock(now)
            .or_else(|| self.ended.then_some(f64::INFINITY))
        else {
            return Vec::new();
        };
        let mut out = Vec::new();
        while self
            .signs
            .front()
            .is_some_and(|s| s.timeline <= clock + 1e-9)
        {
            out.extend(self.signs.pop_front());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(i: u32, fps: f64) -> PoseFrame {
        PoseFrame {
            clip: 0,
            index: i,
            time: (f64::from(i) / fps) as f32,
            timeline: f64::from(i) / fps,
            rotations: Vec::new(),
            weights: Vec::new(),
        }
    }

    #[test]
    fn waits_for_the_delay_then_plays_at_the_clock() {
        let mut p = Playback::new(0.2, 1.0);
        for i in 0..3 {
            p.push_frame(frame(i, 25.0));
        }
        // 0.08 s buffered < 0.2 s: still buffering.
        assert_eq!(p.poll(10.0), Due::Wait);
        for i in 3..30 {
            p.push_frame(frame(i, 25.0));
        }
        let Due::Frame { frame: f, dropped } = p.poll(10.0) else {
            panic!("should start")
        };
        assert_eq!((f.index, dropped), (0, 0));
        // 0.1 s later frames 1 and 2 have passed and 2 is shown; 1 was dropped.
        let Due::Frame { frame: f, dropped } = p.poll(10.1) else {
            panic!("frame due")
        };
        assert_eq!((f.index, dropped), (2, 1));
        assert_eq!(p.poll(10.101), Due::Wait);
    }

    #[test]
    fn speed_scales_the_clock_and_signs_come_on_time() {
        let mut p = Playback::new(0.0, 2.0);
        for i in 0..50 {
            p.push_frame(frame(i, 25.0));
        }
        p.push_sign(SignEvent {
            start: true,
            clip: 0,
            sign: 0,
            gloss: "a".into(),
            timeline: 0.5,
        });
        p.end_of_stream();
        assert!(matches!(p.poll(0.0), Due::Frame { .. }));
        assert!(p.due_signs(0.2).is_empty(), "0.4 s of timeline at 2× speed");
        let Due::Frame { frame: f, .. } = p.poll(0.5) else {
            panic!()
        };
        assert_eq!(f.index, 25);
        assert_eq!(p.due_signs(0.5).len(), 1);
    }

    #[test]
    fn an_underrun_rebuffers_instead_of_running_ahead() {
        let mut p = Playback::new(0.1, 1.0);
        for i in 0..5 {
            p.push_frame(frame(i, 25.0));
        }
        assert!(matches!(p.poll(0.0), Due::Frame { .. }));
        let Due::Frame { frame: f, .. } = p.poll(1.0) else {
            panic!()
        };
        assert_eq!(f.index, 4);
        assert_eq!(p.underruns(), 1);
        // New data after the stall plays from where it is, not 1 s ahead.
        for i in 5..10 {
            p.push_frame(frame(i, 25.0));
        }
        let Due::Frame { frame: f, .. } = p.poll(5.0) else {
            panic!()
        };
        assert_eq!(f.index, 5);
    }
}
