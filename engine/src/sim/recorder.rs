//! Recorder of named channels (SI units) at a chosen sample rate.

/// Declares a model's recorded channels once: an enum `Ch` of column
/// indices (plus `Ch::Count`) and `channel_infos()` with name, SI unit and
/// description in column order.
#[macro_export]
macro_rules! channels {
    ($($idx:ident = $name:literal, $unit:literal, $doc:literal;)*) => {
        /// Column indices of the recorded channels.
        #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
        #[derive(Clone, Copy)]
        #[repr(usize)]
        pub enum Ch { $($idx),* , Count }
        /// Channel descriptions in column order.
        pub fn channel_infos() -> Vec<$crate::sim::ChannelInfo> {
            vec![$($crate::sim::ChannelInfo { name: $name, unit: $unit, doc: $doc }),*]
        }
    };
}

/// Name, unit and description of a recorded channel.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelInfo {
    /// Channel name (also the Parquet column name), e.g. `p2`.
    pub name: &'static str,
    /// SI unit, e.g. `Pa`.
    pub unit: &'static str,
    /// One-line description.
    pub doc: &'static str,
}

/// Recorded samples: a time column and one column per channel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    /// The channels, in column order.
    pub channels: Vec<ChannelInfo>,
    /// Sample times [s].
    pub time: Vec<f64>,
    /// `columns[i][k]` is channel i at `time[k]`.
    pub columns: Vec<Vec<f64>>,
}

impl Recording {
    /// The samples of channel `name`, if recorded.
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        self.channels
            .iter()
            .position(|c| c.name == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// Value of channel `name` at the sample nearest to time `t`.
    pub fn at(&self, name: &str, t: f64) -> Option<f64> {
        let col = self.channel(name)?;
        let k = self
            .time
            .partition_point(|&s| s < t)
            .min(self.time.len().checked_sub(1)?);
        Some(col[k])
    }
}

/// Samples channels every `interval` seconds of simulated time.
#[derive(Clone, Debug)]
pub struct Recorder {
    recording: Recording,
    interval: f64,
    next: f64,
    enabled: bool,
}

impl Recorder {
    /// A recorder of `channels` sampling every `interval` [s]; `enabled = false` records nothing.
    pub fn new(channels: Vec<ChannelInfo>, interval: f64, enabled: bool) -> Self {
        let columns = vec![Vec::new(); channels.len()];
        Self {
            recording: Recording {
                channels,
                time: Vec::new(),
                columns,
            },
            interval,
            next: 0.0,
            enabled,
        }
    }

    /// Whether a sample is due at time `t` [s] (avoid computing channel values otherwise).
    #[inline]
    pub fn due(&self, t: f64) -> bool {
        self.enabled && t >= self.next - 1e-9 * self.interval
    }

    /// Values (samples x channels) recorded so far.
    pub fn values(&self) -> usize {
        self.recording.time.len() * self.recording.channels.len()
    }

    /// Stores one sample; `values` in channel order.
    pub fn push(&mut self, t: f64, values: &[f64]) {
        debug_assert_eq!(values.len(), self.recording.channels.len());
        self.recording.time.push(t);
        for (col, v) in self.recording.columns.iter_mut().zip(values) {
            col.push(*v);
        }
        self.next += self.interval;
    }

    /// The finished recording.
    pub fn finish(self) -> Recording {
        self.recording
    }
}
