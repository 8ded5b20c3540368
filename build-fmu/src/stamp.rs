//! `generationDateAndTime` of the packaged modelDescription.xml: `SOURCE_DATE_EPOCH` if set (the
//! reproducible-builds convention), else the time of the checked-out commit, so that packaging the same
//! commit twice gives the same XML. Outside a git checkout, without SOURCE_DATE_EPOCH, there is no date.

use std::path::Path;
use std::process::Command;

/// The date as xs:dateTime in UTC, e.g. `2026-12-16T13:20:51Z`, or `None` if nothing gives one.
pub fn generation_date_and_time(root: &Path) -> Option<String> {
    let epoch = std::env::var("SOURCE_DATE_EPOCH").ok().or_else(|| commit_time(root))?;
    epoch.trim().parse::<i64>().ok().map(utc)
}

fn commit_time(root: &Path) -> Option<String> {
    let out = Command::new("git")
        .current_dir(root)
        .args(["log", "-1", "--format=%ct"])
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Seconds since 1970-01-01T00:00:00Z as xs:dateTime (proleptic Gregorian calendar).
fn utc(epoch: i64) -> String {
    let (days, secs) = (epoch.div_euclid(86_400), epoch.rem_euclid(86_400));
    // Civil date from a day count (H. Hinnant, "chrono-Compatible Low-Level Date Algorithms").
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        secs / 3600,
        secs % 3600 / 60,
        secs % 60
    )
}

#[cfg(test)]
mod tests {
    use super::utc;

    #[test]
    fn formats_known_instants() {
        assert_eq!(utc(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc(1_797_427_251), "2026-12-16T13:20:51Z");
        assert_eq!(utc(-1), "1969-12-31T23:59:59Z");
    }
}
