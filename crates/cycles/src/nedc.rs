//! The NEDC, generated from the regulation's table of driving operations (UNECE R83/R101
//! Annex 4) with the gears it prescribes for a 5-speed manual gearbox.

use crate::cycle::{Cycle, Phase};

/// How the gearbox is used during an operation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum GearUse {
    /// Standing still in neutral.
    Idle,
    /// Driving in this gear.
    Gear(u8),
    /// Rolling with the clutch disengaged ("K").
    Clutch,
    /// Changing gear ("gc"), clutch disengaged.
    Change,
}

impl GearUse {
    /// The gear recorded for the operation's steps: 0 unless a gear is engaged.
    pub(crate) fn gear(self) -> u8 {
        match self {
            Self::Gear(g) => g,
            Self::Idle | Self::Clutch | Self::Change => 0,
        }
    }
}

/// One row of the regulation's table: speed goes linearly from `from_kmh` to `to_kmh`
/// over `duration_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Operation {
    pub(crate) duration_s: usize,
    pub(crate) from_kmh: f64,
    pub(crate) to_kmh: f64,
    pub(crate) gear_use: GearUse,
}

const fn idle(duration_s: usize) -> Operation {
    ramp(duration_s, 0.0, 0.0, GearUse::Idle)
}

const fn ramp(duration_s: usize, from_kmh: f64, to_kmh: f64, gear_use: GearUse) -> Operation {
    Operation {
        duration_s,
        from_kmh,
        to_kmh,
        gear_use,
    }
}

const fn drive(duration_s: usize, from_kmh: f64, to_kmh: f64, gear: u8) -> Operation {
    ramp(duration_s, from_kmh, to_kmh, GearUse::Gear(gear))
}

/// The regulation lets speed sag during a gear change; holding it keeps the table simple
/// and costs the 0.5 % of ECE distance noted on [`nedc`].
const fn change(duration_s: usize, at_kmh: f64) -> Operation {
    ramp(duration_s, at_kmh, at_kmh, GearUse::Change)
}

const fn coast(duration_s: usize, from_kmh: f64, to_kmh: f64) -> Operation {
    ramp(duration_s, from_kmh, to_kmh, GearUse::Clutch)
}

/// The ECE-15 urban cycle, 195 s.
pub(crate) const ECE15: [Operation; 25] = [
    idle(11),
    drive(4, 0.0, 15.0, 1),
    drive(8, 15.0, 15.0, 1),
    drive(2, 15.0, 10.0, 1),
    coast(3, 10.0, 0.0),
    idle(21),
    drive(5, 0.0, 15.0, 1),
    change(2, 15.0),
    drive(5, 15.0, 32.0, 2),
    drive(24, 32.0, 32.0, 2),
    drive(8, 32.0, 10.0, 2),
    coast(3, 10.0, 0.0),
    idle(21),
    drive(5, 0.0, 15.0, 1),
    change(2, 15.0),
    drive(9, 15.0, 35.0, 2),
    change(2, 35.0),
    drive(8, 35.0, 50.0, 3),
    drive(12, 50.0, 50.0, 3),
    drive(8, 50.0, 35.0, 3),
    drive(13, 35.0, 35.0, 3),
    change(2, 35.0),
    drive(7, 35.0, 10.0, 2),
    coast(3, 10.0, 0.0),
    idle(7),
];

/// The extra-urban driving cycle, 400 s.
pub(crate) const EUDC: [Operation; 21] = [
    idle(20),
    drive(5, 0.0, 15.0, 1),
    change(2, 15.0),
    drive(9, 15.0, 35.0, 2),
    change(2, 35.0),
    drive(8, 35.0, 50.0, 3),
    change(2, 50.0),
    drive(13, 50.0, 70.0, 4),
    drive(50, 70.0, 70.0, 5),
    drive(8, 70.0, 50.0, 4),
    drive(69, 50.0, 50.0, 4),
    drive(13, 50.0, 70.0, 4),
    drive(50, 70.0, 70.0, 5),
    drive(35, 70.0, 100.0, 5),
    drive(30, 100.0, 100.0, 5),
    drive(20, 100.0, 120.0, 5),
    drive(10, 120.0, 120.0, 5),
    drive(16, 120.0, 80.0, 5),
    drive(8, 80.0, 50.0, 5),
    coast(10, 50.0, 0.0),
    idle(20),
];

/// Appends the operations' speed samples (after the one already in `speed_m_s`) and gears.
fn append(ops: &[Operation], speed_m_s: &mut Vec<f64>, gear: &mut Vec<u8>) {
    for op in ops {
        for i in 1..=op.duration_s {
            let frac = i as f64 / op.duration_s as f64;
            speed_m_s.push((op.from_kmh + (op.to_kmh - op.from_kmh) * frac) / 3.6);
            gear.push(op.gear_use.gear());
        }
    }
}

/// Steps in one ECE-15 cycle.
pub const ECE15_STEPS: usize = 195;

/// The New European Driving Cycle: four ECE-15 urban cycles (phase `ece`, steps 0..780)
/// then the EUDC (phase `eudc`, steps 780..1180), 1180 s, with the regulation's gears for a
/// 5-speed manual (0 while idling, coasting with the clutch disengaged or changing gear).
///
/// Each operation of the regulation's table spans its duration in steps, accelerations and
/// decelerations linear, steady and gear-change rows at constant speed. By the trapezoid rule
/// an ECE-15 then covers 1.018 km, 0.5 % above the regulation's theoretical 1.013 km (which
/// lets speed sag during gear changes); the EUDC covers 6.955 km as the regulation says, and
/// the whole cycle 11.028 km against the regulation's 11.007 km (+0.2 %).
pub fn nedc() -> Cycle {
    let mut speed_m_s = vec![0.0];
    let mut gear = Vec::with_capacity(1180);
    for _ in 0..4 {
        append(&ECE15, &mut speed_m_s, &mut gear);
    }
    let urban_end = gear.len();
    append(&EUDC, &mut speed_m_s, &mut gear);
    let n = gear.len();
    Cycle {
        name: "nedc".into(),
        speed_m_s,
        grade: vec![0.0; n],
        gear: Some(gear),
        phases: vec![
            Phase::new("ece", 0, urban_end),
            Phase::new("eudc", urban_end, n),
        ],
        soak_s: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A typo in the tables would show up as a jump in speed between operations.
    #[test]
    fn operations_join_up() {
        for ops in [&ECE15[..], &EUDC[..]] {
            let mut end = 0.0;
            for op in ops {
                assert_eq!(
                    op.from_kmh, end,
                    "operation {op:?} starts off the previous end"
                );
                end = op.to_kmh;
            }
            assert_eq!(end, 0.0);
        }
    }

    #[test]
    fn durations_match_the_regulation() {
        let total = |ops: &[Operation]| ops.iter().map(|o| o.duration_s).sum::<usize>();
        assert_eq!(total(&ECE15), ECE15_STEPS);
        assert_eq!(total(&EUDC), 400);
    }
}
