//! Replay of a recorded planar trajectory from CSV.
//!
//! Format: a header line naming the columns `time,x,y,yaw` and optionally `arm_reach` (any
//! order), then one sample per line: time (s, strictly increasing), x, y (m), yaw (rad),
//! arm_reach (in [0, 1], 0 when the column is absent). Blank lines and lines starting with `#`
//! are skipped. Unknown columns are an error, so a misspelt `arm_reach` is never silently 0.
//!
//! Yaw is unwrapped on reading (each step taken the short way round), because a tracker's yaw
//! jumping from +pi to -pi is a small turn, not a spin at an absurd rate.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::{HumanError, HumanPose, HumanPoseRate};
use crate::math::wrap_angle;

/// One recorded sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectorySample {
    /// Time (s).
    pub time: f64,
    /// The pose at that time.
    pub pose: HumanPose,
}

/// A recorded trajectory, sampled by linear interpolation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    samples: Vec<TrajectorySample>,
}

/// The columns, in the order of `COLUMN_NAMES`.
const COLUMN_NAMES: [&str; 5] = ["time", "x", "y", "yaw", "arm_reach"];
const ARM_REACH: usize = 4;

/// Which field of a line holds each column (`None`: arm_reach absent).
struct Header {
    field_of: [Option<usize>; 5],
    width: usize,
}

impl Header {
    fn parse(line: usize, text: &str) -> Result<Header, HumanError> {
        let mut field_of = [None; 5];
        let mut width = 0;
        for (field, name) in text.split(',').map(str::trim).enumerate() {
            width += 1;
            let Some(column) = COLUMN_NAMES.iter().position(|c| *c == name) else {
                return Err(HumanError::UnknownColumn {
                    line,
                    column: name.to_string(),
                });
            };
            if field_of[column].replace(field).is_some() {
                return Err(HumanError::DuplicateColumn {
                    line,
                    column: name.to_string(),
                });
            }
        }
        if let Some(missing) = (0..ARM_REACH).find(|c| field_of[*c].is_none()) {
            return Err(HumanError::MissingColumn {
                line,
                column: COLUMN_NAMES[missing],
            });
        }
        Ok(Header { field_of, width })
    }

    fn parse_sample(&self, line: usize, text: &str) -> Result<TrajectorySample, HumanError> {
        let fields: [Option<&str>; 5] = {
            let mut fields = [None; 5];
            let mut found = 0;
            for field in text.split(',') {
                if let Some(slot) = fields.get_mut(found) {
                    *slot = Some(field.trim());
                }
                found += 1;
            }
            if found != self.width {
                return Err(HumanError::FieldCount {
                    line,
                    expected: self.width,
                    found,
                });
            }
            fields
        };
        let mut values = [0.0; 5];
        for (column, value) in values.iter_mut().enumerate() {
            if let Some(field) = self.field_of[column] {
                *value = parse_field(line, COLUMN_NAMES[column], fields[field].unwrap_or(""))?;
            }
        }
        let [time, x, y, yaw, arm_reach] = values;
        if !(0.0..=1.0).contains(&arm_reach) {
            return Err(HumanError::ArmReachOutOfRange {
                line,
                value: arm_reach,
            });
        }
        Ok(TrajectorySample {
            time,
            pose: HumanPose {
                x,
                y,
                yaw,
                arm_reach,
            },
        })
    }
}

fn parse_field(line: usize, column: &'static str, text: &str) -> Result<f64, HumanError> {
    let value: f64 = text.parse().map_err(|_| HumanError::NotANumber {
        line,
        column,
        text: text.to_string(),
    })?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(HumanError::NonFinite {
            line,
            column,
            value,
        })
    }
}

impl Trajectory {
    /// Parse CSV text (see the module documentation); errors name the 1-based line.
    pub fn from_csv(text: &str) -> Result<Trajectory, HumanError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((header_line, header_text)) = lines.next() else {
            return Err(HumanError::EmptyCsv);
        };
        let header = Header::parse(header_line, header_text)?;
        let mut samples: Vec<TrajectorySample> = Vec::new();
        for (line, text) in lines {
            let mut sample = header.parse_sample(line, text)?;
            if let Some(previous) = samples.last() {
                if sample.time <= previous.time {
                    return Err(HumanError::NonMonotonicTime {
                        line,
                        time: sample.time,
                        previous: previous.time,
                    });
                }
                sample.pose.yaw =
                    previous.pose.yaw + wrap_angle(sample.pose.yaw - previous.pose.yaw);
            }
            samples.push(sample);
        }
        if samples.is_empty() {
            return Err(HumanError::NoSamples);
        }
        Ok(Trajectory { samples })
    }

    /// CSV text with header `time,x,y,yaw,arm_reach`; [`Trajectory::from_csv`] reads it back
    /// exactly (shortest round-trip float formatting).
    pub fn to_csv(&self) -> String {
        let mut out = String::from("time,x,y,yaw,arm_reach\n");
        for s in &self.samples {
            let p = &s.pose;
            // Writing to a String cannot fail.
            let _ = writeln!(
                out,
                "{:?},{:?},{:?},{:?},{:?}",
                s.time, p.x, p.y, p.yaw, p.arm_reach
            );
        }
        out
    }

    /// The samples (yaw unwrapped).
    pub fn samples(&self) -> &[TrajectorySample] {
        &self.samples
    }

    /// The same trajectory moved by `offset` (m).
    pub fn translated(mut self, offset: [f64; 2]) -> Self {
        for s in &mut self.samples {
            s.pose.x += offset[0];
            s.pose.y += offset[1];
        }
        self
    }

    /// Interpolated pose and the slope of the current segment at `t` (s). A segment holds from
    /// its start sample (inclusive) to the next; before the first and from the last sample on,
    /// the end pose holds with zero rate.
    pub(super) fn sample(&self, t: f64) -> (HumanPose, HumanPoseRate) {
        let (first, last) = match (self.samples.first(), self.samples.last()) {
            (Some(first), Some(last)) => (first, last),
            _ => return (HumanPose::NAN, HumanPoseRate::NAN),
        };
        if t < first.time {
            return (first.pose, HumanPoseRate::ZERO);
        }
        if t >= last.time {
            return (last.pose, HumanPoseRate::ZERO);
        }
        let index = self.samples.partition_point(|s| s.time <= t) - 1;
        let (s0, s1) = (&self.samples[index], &self.samples[index + 1]);
        let dt = s1.time - s0.time;
        let (p0, p1) = (&s0.pose, &s1.pose);
        let rate = HumanPoseRate {
            x: (p1.x - p0.x) / dt,
            y: (p1.y - p0.y) / dt,
            yaw: (p1.yaw - p0.yaw) / dt,
            arm_reach: (p1.arm_reach - p0.arm_reach) / dt,
        };
        let tau = t - s0.time;
        let pose = HumanPose {
            x: p0.x + rate.x * tau,
            y: p0.y + rate.y * tau,
            yaw: p0.yaw + rate.yaw * tau,
            arm_reach: p0.arm_reach + rate.arm_reach * tau,
        };
        (pose, rate)
    }
}
