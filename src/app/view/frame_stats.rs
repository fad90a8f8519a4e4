//! How long recent frames took on the CPU, as eframe measures them: the
//! About line shows the median, and the browser tests read it.

use std::collections::VecDeque;

use crate::app::consts::FRAME_STATS;

/// The frames drawn so far and the CPU time of the last [`FRAME_STATS`].
pub struct FrameStats {
    /// CPU time of recent frames (s), newest last.
    cpu: VecDeque<f32>,
    frames: u64,
}

impl Default for FrameStats {
    fn default() -> Self {
        Self {
            cpu: VecDeque::with_capacity(FRAME_STATS),
            frames: 0,
        }
    }
}

impl FrameStats {
    /// Counts a frame and remembers its CPU time, if eframe measured it.
    pub fn record(&mut self, frame: &eframe::Frame) {
        if let Some(cpu) = frame.info().cpu_usage {
            if self.cpu.len() == FRAME_STATS {
                self.cpu.pop_front();
            }
            self.cpu.push_back(cpu);
        }
        self.frames += 1;
    }

    /// Frames drawn so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// How many frames the median is over.
    pub fn measured(&self) -> usize {
        self.cpu.len()
    }

    /// Median CPU time of the recent frames (ms).
    pub fn median_ms(&self) -> Option<f64> {
        let mut v: Vec<f32> = self.cpu.iter().copied().collect();
        v.sort_by(f32::total_cmp);
        v.get(v.len() / 2).map(|s| *s as f64 * 1e3)
    }
}
