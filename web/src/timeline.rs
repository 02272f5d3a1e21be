//! Playback of a trial: a clock over the trajectory's duration that plays, pauses,
//! scrubs and steps one control period at a time, and the sample index it shows.

/// Playback state of one trial.
#[derive(Debug, Clone, PartialEq)]
pub struct Timeline {
    /// Current time from the start of the motion, seconds.
    pub t_s: f64,
    /// Total length (arm motion and ring flight), seconds.
    pub duration_s: f64,
    /// Control period, seconds (one arrow-key step).
    pub dt_s: f64,
    pub playing: bool,
    /// Playback speed (1 = real time).
    pub speed: f64,
    /// Start again at 0 after reaching the end.
    pub looping: bool,
}

impl Timeline {
    pub fn new(duration_s: f64, dt_s: f64) -> Self {
        Self {
            t_s: 0.0,
            duration_s: duration_s.max(0.0),
            dt_s,
            playing: false,
            speed: 1.0,
            looping: true,
        }
    }

    /// Advances by a wall-clock interval while playing.
    pub fn advance(&mut self, wall_dt_s: f64) {
        if !self.playing {
            return;
        }
        self.t_s += wall_dt_s.max(0.0) * self.speed;
        if self.t_s > self.duration_s {
            if self.looping && self.duration_s > 0.0 {
                self.t_s %= self.duration_s;
            } else {
                self.t_s = self.duration_s;
                self.playing = false;
            }
        }
    }

    /// Jumps to a time (clamped to the trial).
    pub fn seek(&mut self, t_s: f64) {
        self.t_s = if t_s.is_finite() {
            t_s.clamp(0.0, self.duration_s)
        } else {
            0.0
        };
    }

    /// Steps `n` control periods forward (negative: back) and pauses.
    pub fn step(&mut self, n: i64) {
        self.playing = false;
        let k = (self.t_s / self.dt_s).round() as i64 + n;
        self.seek(k as f64 * self.dt_s);
    }

    pub fn toggle(&mut self) {
        if !self.playing && self.t_s >= self.duration_s {
            self.t_s = 0.0;
        }
        self.playing = !self.playing;
    }

    /// Index of the sample shown at the current time in a series of `len` samples at
    /// the control rate (the last sample is held after the series ends).
    pub fn index(&self, len: usize) -> usize {
        if len == 0 {
            return 0;
        }
        ((self.t_s / self.dt_s).round() as usize).min(len - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plays_loops_and_stops_when_not_looping() {
        let mut t = Timeline::new(1.0, 1.0 / 240.0);
        t.advance(0.5);
        assert_eq!(t.t_s, 0.0, "paused clock must not move");
        t.toggle();
        t.advance(0.75);
        t.advance(0.5);
        assert!((t.t_s - 0.25).abs() < 1e-12);
        t.looping = false;
        t.advance(2.0);
        assert_eq!(t.t_s, 1.0);
        assert!(!t.playing);
        t.toggle();
        assert_eq!(t.t_s, 0.0, "play at the end restarts");
    }

    #[test]
    fn steps_by_control_periods_and_indexes_samples() {
        let mut t = Timeline::new(1.0, 0.01);
        t.step(3);
        assert!((t.t_s - 0.03).abs() < 1e-12);
        assert_eq!(t.index(100), 3);
        t.step(-10);
        assert_eq!(t.t_s, 0.0);
        t.seek(5.0);
        assert_eq!(t.index(50), 49);
        assert_eq!(t.index(0), 0);
    }
}
