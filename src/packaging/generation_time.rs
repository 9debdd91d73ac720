//! `generationDateAndTime`: from `SOURCE_DATE_EPOCH` or the commit time, so that packaging
//! one commit twice gives the same bytes.

use super::PackageError;

/// A UTC time in whole seconds since 1970, written as `generationDateAndTime`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GenerationTime {
    /// Seconds since 1970-01-01T00:00:00Z.
    pub epoch_seconds: i64,
}

impl GenerationTime {
    /// Parse `SOURCE_DATE_EPOCH`-style text: a whole number of seconds.
    pub fn parse(text: &str) -> Result<Self, PackageError> {
        let epoch_seconds = text.trim().parse().map_err(|_| {
            PackageError::GenerationTime(format!(
                "SOURCE_DATE_EPOCH must be whole seconds since 1970, not '{text}'"
            ))
        })?;
        Ok(GenerationTime { epoch_seconds })
    }

    /// From `SOURCE_DATE_EPOCH`, else the commit time of `HEAD` (`git log -1 --format=%ct`
    /// in the working directory), so that packaging one commit twice gives the same FMUs.
    pub fn from_environment() -> Result<Self, PackageError> {
        if let Ok(text) = std::env::var("SOURCE_DATE_EPOCH") {
            return GenerationTime::parse(&text);
        }
        let output = std::process::Command::new("git")
            .args(["log", "-1", "--format=%ct"])
            .output()
            .map_err(|e| PackageError::GenerationTime(format!("set SOURCE_DATE_EPOCH ({e})")))?;
        if !output.status.success() {
            return Err(PackageError::GenerationTime(
                "set SOURCE_DATE_EPOCH: no git commit to take the time from".into(),
            ));
        }
        GenerationTime::parse(&String::from_utf8_lossy(&output.stdout))
    }

    /// `YYYY-MM-DDThh:mm:ssZ` (xs:dateTime in UTC).
    pub fn xs_date_time(self) -> String {
        let days = self.epoch_seconds.div_euclid(86_400);
        let secs = self.epoch_seconds.rem_euclid(86_400);
        let (year, month, day) = civil_from_days(days);
        format!(
            "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
            secs / 3600,
            secs % 3600 / 60,
            secs % 60
        )
    }
}

/// Proleptic Gregorian (year, month, day) of a day count since 1970-01-01 (H. Hinnant's
/// `civil_from_days`).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Oracle: count whole years and months from 1970 (or back from it) with the Gregorian
    /// leap rule, a day at a time within the month.
    fn naive_date(days: i64) -> (i64, u32, u32) {
        let leap = |y: i64| (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
        let year_len = |y: i64| if leap(y) { 366 } else { 365 };
        let (mut year, mut rest) = (1970, days);
        while rest < 0 {
            year -= 1;
            rest += year_len(year);
        }
        while rest >= year_len(year) {
            rest -= year_len(year);
            year += 1;
        }
        let months = [
            31,
            if leap(year) { 29 } else { 28 },
            31,
            30,
            31,
            30,
            31,
            31,
            30,
            31,
            30,
            31,
        ];
        let mut month = 0;
        while rest >= months[month] {
            rest -= months[month];
            month += 1;
        }
        (year, month as u32 + 1, rest as u32 + 1)
    }

    #[test]
    fn generation_time_is_the_gregorian_utc_date() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(12);
        // 1900..2400, with the century and leap-day edges.
        let mut seconds: Vec<i64> = (0..2000)
            .map(|_| rng.gen_range(-2_208_988_800..13_569_465_600))
            .collect();
        seconds.extend([
            0,
            -1,
            951_782_400,
            951_868_799,
            4_107_456_000,
            4_107_542_399,
        ]);
        for s in seconds {
            let (y, m, d) = naive_date(s.div_euclid(86_400));
            let r = s.rem_euclid(86_400);
            let want = format!(
                "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
                r / 3600,
                r / 60 % 60,
                r % 60
            );
            assert_eq!(
                GenerationTime { epoch_seconds: s }.xs_date_time(),
                want,
                "{s}"
            );
        }
        assert_eq!(GenerationTime::parse(" 42\n").unwrap().epoch_seconds, 42);
        for bad in ["", "1.5", "yesterday"] {
            assert!(GenerationTime::parse(bad).is_err(), "{bad}");
        }
    }
}
