//! Epochs and time scales at the edges of the engine: parsing an epoch written with an explicit
//! time scale, TDB seconds past J2000 for the ephemerides, Julian and Besselian epochs, and UTC
//! before 1972.
//!
//! Everything is built on `hifitime::Epoch`. This module is not the simulation clock: inside the
//! equations of motion time is `f64` seconds since the phase-start epoch and the master clock is an
//! integer nanosecond count; this module only turns what a user writes into an `Epoch` and an
//! `Epoch` into the numbers models need.
//!
//! **UTC before 1972.** hifitime counts only the IERS leap seconds, so it takes TAI−UTC = 0 before
//! 1972 and ignores the 1961–1971 rate offsets (worth up to about 4.3 s in 1968). We implement the
//! SOFA `iauDat` table instead, steps and drift terms included, for every UTC epoch from
//! 1960-01-01 on, and refuse UTC before 1960 (UTC did not exist; give the epoch in TT or TAI).
//! UTC epochs are therefore converted here and returned as TAI-scale `Epoch`s; use
//! [`utc_calendar`] (not hifitime's UTC printing) to show them as UTC.

use std::fmt;

use hifitime::{Duration, Epoch, TimeScale, Unit};

/// JD (TT) of the Besselian epoch B1950.0 [ERFA `eraEpb2jd(1950.0)`, verified in
/// `tests/reference/data/ephem_erfa_besselian.tsv`]. As an f64 this is good to 20 µs; for an
/// exact `Epoch` use `epoch_from_besselian(1950.0)` or `parse_epoch("B1950.0")`.
pub const B1950_JD_TT: f64 = 2_433_282.423_459_05;
/// JD (TT, or TDB for ephemerides) of J2000.0, 2000-01-01 12:00.
pub const J2000_JD: f64 = 2_451_545.0;
/// Offset between Julian dates and modified Julian dates (MJD = JD − 2400000.5).
pub const MJD_OFFSET_DAYS: f64 = 2_400_000.5;
/// Seconds per day.
pub const SECONDS_PER_DAY: f64 = 86_400.0;
/// Days in a Julian year.
pub const DAYS_PER_JULIAN_YEAR: f64 = 365.25;
/// Length of the tropical year used in Besselian epochs, days [Lieske 1979, A&A 73, 282; ERFA `epb`].
pub const DAYS_PER_TROPICAL_YEAR: f64 = 365.242_198_781;
/// B1900.0 in days from J2000 (TT) [ERFA `epb`: D1900 = 36524.68648]. Kept relative to J2000
/// because the absolute JD 2415020.31352 is only good to 20 µs as an f64.
pub const B1900_DAYS_FROM_J2000_TT: f64 = -36_524.686_48;

/// Errors from parsing epochs and converting time scales.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum TimeError {
    /// The epoch text does not end with a time scale.
    #[error(
        "epoch `{input}` has no time scale: write it as e.g. `{input} UTC` (accepted: UTC, TAI, TT, TDB, ET, GPST)"
    )]
    MissingScale {
        /// The text as given.
        input: String,
    },
    /// The time scale is not one we accept.
    #[error("epoch `{input}`: unknown time scale `{scale}`{}", did_you_mean(.suggestion))]
    UnknownScale {
        /// The text as given.
        input: String,
        /// The scale word found.
        scale: String,
        /// Closest accepted scale, if any is close.
        suggestion: Option<&'static str>,
    },
    /// The text is not in one of the accepted forms.
    #[error("epoch `{input}`: {reason}; accepted forms: `1968-12-21T12:51:00 UTC`, `JD 2433282.42345905 TT`, `MJD 40211.5 TAI`, `B1950.0`, `J2000.0`")]
    Syntax {
        /// The text as given.
        input: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// The calendar fields do not form a valid date and time.
    #[error("invalid calendar date/time {year:04}-{month:02}-{day:02} {hour:02}:{minute:02}:{second} in {scale}")]
    InvalidCalendar {
        /// Year.
        year: i32,
        /// Month 1–12.
        month: u8,
        /// Day of month.
        day: u8,
        /// Hour.
        hour: u8,
        /// Minute.
        minute: u8,
        /// Seconds.
        second: f64,
        /// Time scale name.
        scale: &'static str,
    },
    /// UTC is defined from 1960-01-01 only.
    #[error("utc epoch in {year} is before 1960-01-01, where utc is not defined; give the epoch in TT or TAI instead (e.g. `JD 2433282.42345905 TT`)")]
    UtcBefore1960 {
        /// Year of the rejected epoch.
        year: i32,
    },
    /// A number that must be finite was not.
    #[error("{what} must be finite, got {value}")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
    },
}

fn did_you_mean(s: &Option<&'static str>) -> String {
    match s {
        Some(x) => format!(" (did you mean `{x}`?)"),
        None => " (accepted: UTC, TAI, TT, TDB, ET, GPST)".to_string(),
    }
}

const SCALES: [(&str, Scale); 7] = [
    ("UTC", Scale::Utc),
    ("TAI", Scale::Tai),
    ("TT", Scale::Tt),
    ("TDT", Scale::Tt),
    ("TDB", Scale::Tdb),
    ("ET", Scale::Et),
    ("GPST", Scale::Gpst),
];

/// Time scale of an input epoch. UTC is handled here (SOFA `dat`), the others by hifitime.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scale {
    Utc,
    Tai,
    Tt,
    Tdb,
    Et,
    Gpst,
}

impl Scale {
    fn hifitime(self) -> TimeScale {
        match self {
            Scale::Utc | Scale::Tai => TimeScale::TAI,
            Scale::Tt => TimeScale::TT,
            Scale::Tdb => TimeScale::TDB,
            Scale::Et => TimeScale::ET,
            Scale::Gpst => TimeScale::GPST,
        }
    }
    fn name(self) -> &'static str {
        match self {
            Scale::Utc => "UTC",
            Scale::Tai => "TAI",
            Scale::Tt => "TT",
            Scale::Tdb => "TDB",
            Scale::Et => "ET",
            Scale::Gpst => "GPST",
        }
    }
}

fn parse_scale(input: &str, word: &str) -> Result<Scale, TimeError> {
    let up = word.to_ascii_uppercase();
    if let Some((_, s)) = SCALES.iter().find(|(n, _)| *n == up) {
        return Ok(*s);
    }
    let suggestion = SCALES
        .iter()
        .map(|(n, _)| (*n, strsim::levenshtein(n, &up)))
        .filter(|(_, d)| *d <= 1)
        .min_by_key(|(_, d)| *d)
        .map(|(n, _)| n);
    Err(TimeError::UnknownScale { input: input.to_string(), scale: word.to_string(), suggestion })
}

/// Parses an epoch written with an explicit time scale.
///
/// Accepted forms (the scale word is case-insensitive):
/// - `YYYY-MM-DDTHH:MM:SS[.fffffffff] SCALE` (a space may replace the `T`; `YYYY-MM-DD SCALE` is
///   midnight), e.g. `1968-12-21T12:51:00 UTC`, `2000-01-01T12:00:00 TT`;
/// - `JD <days> SCALE` and `MJD <days> SCALE`, e.g. `JD 2433282.42345905 TT` (the integer and
///   fractional parts are read separately, so no precision is lost);
/// - `B<year>` (Besselian epoch, TT) and `J<year>` (Julian epoch, TT), e.g. `B1950.0`, `J2000.0`,
///   optionally followed by `TT`.
///
/// SCALE is one of UTC, TAI, TT (or TDT), TDB, ET (SPICE's approximation of TDB), GPST. UTC is
/// converted with the SOFA TAI−UTC table including the 1960–1971 drift terms and the result is a
/// TAI-scale `Epoch`; other scales keep their scale.
pub fn parse_epoch(text: &str) -> Result<Epoch, TimeError> {
    let input = text.trim();
    let words: Vec<&str> = input.split_whitespace().collect();
    let syntax = |reason: &'static str| TimeError::Syntax { input: input.to_string(), reason };
    let first = *words.first().ok_or_else(|| syntax("empty epoch"))?;
    let upper = first.to_ascii_uppercase();

    // Besselian and Julian epochs: implicitly TT.
    if (upper.starts_with('B') || upper.starts_with('J'))
        && upper.len() > 1
        && upper[1..].chars().all(|c| c.is_ascii_digit() || c == '.')
    {
        match words.len() {
            1 => {}
            2 if parse_scale(input, words[1])? == Scale::Tt => {}
            2 => return Err(syntax("besselian and julian epochs are in TT; drop the scale or write TT")),
            _ => return Err(syntax("unexpected text after the epoch")),
        }
        let year: f64 = upper[1..].parse().map_err(|_| syntax("the epoch year is not a number"))?;
        return if upper.starts_with('B') { epoch_from_besselian(year) } else { epoch_from_julian_epoch(year) };
    }

    if upper == "JD" || upper == "MJD" {
        if words.len() < 3 {
            return if words.len() == 2 {
                Err(TimeError::MissingScale { input: input.to_string() })
            } else {
                Err(syntax("no day number after JD/MJD"))
            };
        }
        if words.len() > 3 {
            return Err(syntax("unexpected text after the time scale"));
        }
        let scale = parse_scale(input, words[2])?;
        let (int_days, frac_days) =
            split_decimal(words[1]).ok_or_else(|| syntax("the day number is not a decimal number"))?;
        let offset = if upper == "JD" { 0.0 } else { MJD_OFFSET_DAYS };
        return epoch_from_jd(int_days as f64 + offset, frac_days, scale);
    }

    // Calendar form.
    let (date, time, scale_word) = match words.len() {
        1 => return Err(TimeError::MissingScale { input: input.to_string() }),
        2 => {
            if let Some((d, t)) = words[0].split_once(['T', 't']) {
                (d, Some(t), words[1])
            } else {
                (words[0], None, words[1])
            }
        }
        3 if !words[0].contains(['T', 't']) => (words[0], Some(words[1]), words[2]),
        3 => {
            return Err(syntax("unexpected text after the time scale"));
        }
        _ => return Err(syntax("too many words")),
    };
    // A missing scale reads as a time word (`2000-01-01 12:00:00`).
    if scale_word.contains(':') {
        return Err(TimeError::MissingScale { input: input.to_string() });
    }
    let scale = parse_scale(input, scale_word)?;
    let mut d = date.splitn(3, '-');
    let (y, mo, dd) = match (d.next(), d.next(), d.next()) {
        (Some(y), Some(m), Some(dd)) => (y, m, dd),
        _ => return Err(syntax("the date is not YYYY-MM-DD")),
    };
    let year: i32 = y.parse().map_err(|_| syntax("the year is not an integer"))?;
    let month: u8 = mo.parse().map_err(|_| syntax("the month is not an integer"))?;
    let day: u8 = dd.parse().map_err(|_| syntax("the day is not an integer"))?;
    let (hour, minute, sec, nanos) = match time {
        None => (0, 0, 0, 0),
        Some(t) => {
            let mut p = t.splitn(3, ':');
            let h: u8 = p.next().and_then(|x| x.parse().ok()).ok_or_else(|| syntax("the hour is not an integer"))?;
            let mi: u8 = p.next().and_then(|x| x.parse().ok()).ok_or_else(|| syntax("the time is not HH:MM[:SS]"))?;
            let (s, ns) = match p.next() {
                None => (0, 0),
                Some(s) => parse_seconds(s).ok_or_else(|| syntax("the seconds are not a number"))?,
            };
            (h, mi, s, ns)
        }
    };
    epoch_from_calendar(CalendarTime { year, month, day, hour, minute, second: sec, nanos }, scale)
}

/// A calendar date and time with whole seconds and nanoseconds.
#[derive(Debug, Clone, Copy)]
struct CalendarTime {
    year: i32,
    month: u8,
    day: u8,
    hour: u8,
    minute: u8,
    second: u8,
    nanos: u32,
}

impl CalendarTime {
    fn seconds_of_day(&self) -> f64 {
        f64::from(self.hour) * 3600.0
            + f64::from(self.minute) * 60.0
            + f64::from(self.second)
            + f64::from(self.nanos) * 1e-9
    }
    fn invalid(&self, scale: &'static str) -> TimeError {
        TimeError::InvalidCalendar {
            year: self.year,
            month: self.month,
            day: self.day,
            hour: self.hour,
            minute: self.minute,
            second: f64::from(self.second) + f64::from(self.nanos) * 1e-9,
            scale,
        }
    }
}

/// Splits "123.456" into (123, 0.456) exactly enough (the fraction as its own f64).
fn split_decimal(s: &str) -> Option<(i64, f64)> {
    let neg = s.starts_with('-');
    let body = s.strip_prefix(['-', '+']).unwrap_or(s);
    let (i, f) = body.split_once('.').unwrap_or((body, ""));
    if i.is_empty() && f.is_empty() {
        return None;
    }
    if !i.chars().all(|c| c.is_ascii_digit()) || !f.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    let int: i64 = if i.is_empty() { 0 } else { i.parse().ok()? };
    let frac: f64 = if f.is_empty() { 0.0 } else { format!("0.{f}").parse().ok()? };
    Some(if neg { (-int, -frac) } else { (int, frac) })
}

/// Parses "SS[.fffffffff]" into whole seconds and nanoseconds (rounded to the nearest ns).
fn parse_seconds(s: &str) -> Option<(u8, u32)> {
    let (w, f) = s.split_once('.').unwrap_or((s, ""));
    if w.is_empty() || !w.chars().all(|c| c.is_ascii_digit()) || !f.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    let whole: u8 = w.parse().ok()?;
    let mut digits: Vec<u8> = f.bytes().map(|b| b - b'0').collect();
    let round_up = digits.len() > 9 && digits[9] >= 5;
    digits.resize(9, 0);
    let mut ns = digits.iter().fold(0u32, |acc, d| acc * 10 + u32::from(*d));
    if round_up {
        ns += 1;
    }
    if ns >= 1_000_000_000 {
        return Some((whole.checked_add(1)?, ns - 1_000_000_000));
    }
    Some((whole, ns))
}

fn epoch_from_calendar(c: CalendarTime, scale: Scale) -> Result<Epoch, TimeError> {
    if scale != Scale::Utc {
        return Epoch::maybe_from_gregorian(
            c.year,
            c.month,
            c.day,
            c.hour,
            c.minute,
            c.second,
            c.nanos,
            scale.hifitime(),
        )
        .map_err(|_| c.invalid(scale.name()));
    }
    if c.year < 1960 {
        return Err(TimeError::UtcBefore1960 { year: c.year });
    }
    // The calendar fields as a TAI-scale label; a leap second (:60) is built as :59 + 1 s.
    let leap = c.second == 60;
    let label = Epoch::maybe_from_gregorian_tai(
        c.year,
        c.month,
        c.day,
        c.hour,
        c.minute,
        if leap { 59 } else { c.second },
        c.nanos,
    )
    .map_err(|_| c.invalid("UTC"))?;
    let mjd0 = mjd_of_midnight(c.year, c.month, c.day);
    if leap {
        // Second 60 exists only in the positive step that ends a day (a leap second after 1972,
        // a fraction of a second at some 1961-1971 steps), and lasts as long as the step.
        let step = tai_minus_utc_at_mjd(mjd0 + 1.0) - tai_minus_utc_at_mjd(mjd0 + 1.0 - 1e-9);
        if c.hour != 23 || c.minute != 59 || f64::from(c.nanos) * 1e-9 >= step {
            return Err(c.invalid("UTC"));
        }
    }
    // Inside a leap second TAI−UTC is still the value of the day that ends with it.
    let sod = c.seconds_of_day() - if leap { 1.0 } else { 0.0 };
    let dat = tai_minus_utc_at_mjd(mjd0 + sod / SECONDS_PER_DAY);
    Ok(label + Duration::from_seconds(dat + if leap { 1.0 } else { 0.0 }))
}

/// Builds an epoch from a two-part Julian date in `scale` (JD = `jd1` + `jd2`).
fn epoch_from_jd(jd1: f64, jd2: f64, scale: Scale) -> Result<Epoch, TimeError> {
    if !jd1.is_finite() || !jd2.is_finite() {
        return Err(TimeError::NonFinite { what: "julian date", value: jd1 + jd2 });
    }
    let (day_int, frac) = normalise_jd(jd1, jd2);
    // Whole days from J2000 (noon), then the fraction, as exact Durations.
    let whole_days = day_int - J2000_JD; // integer-valued f64 minus 2451545.0, exact
    if scale != Scale::Utc {
        let ts = scale.hifitime();
        let j2000 = Epoch::from_gregorian(2000, 1, 1, 12, 0, 0, 0, ts);
        return Ok(j2000 + Unit::Day * (whole_days as i64) + Duration::from_days(frac));
    }
    // UTC: JDs start at noon; move to the civil day starting at midnight, whose fraction times
    // 86400 is the UTC clock reading (a leap second cannot be written this way).
    let (mjd_midnight, sec_of_day) = if frac >= 0.5 {
        (day_int - MJD_OFFSET_DAYS + 0.5, (frac - 0.5) * SECONDS_PER_DAY)
    } else {
        (day_int - MJD_OFFSET_DAYS - 0.5, (frac + 0.5) * SECONDS_PER_DAY)
    };
    let (year, _, _) = calendar_of_mjd(mjd_midnight as i64);
    if year < 1960 {
        return Err(TimeError::UtcBefore1960 { year });
    }
    let j2000_tai_label = Epoch::from_gregorian_tai(2000, 1, 1, 0, 0, 0, 0);
    let midnight_label = j2000_tai_label + Unit::Day * ((mjd_midnight - 51_544.0) as i64);
    let dat = tai_minus_utc_at_mjd(mjd_midnight + sec_of_day / SECONDS_PER_DAY);
    Ok(midnight_label + Duration::from_seconds(sec_of_day + dat))
}

/// Splits a two-part JD into an integer-valued part and a fraction in [0, 1).
fn normalise_jd(jd1: f64, jd2: f64) -> (f64, f64) {
    let i1 = jd1.floor();
    let i2 = jd2.floor();
    let mut int = i1 + i2;
    let mut frac = (jd1 - i1) + (jd2 - i2);
    if frac >= 1.0 {
        frac -= 1.0;
        int += 1.0;
    }
    (int, frac)
}

/// MJD of 0h on a Gregorian calendar date [Fliegel & Van Flandern 1968, as in ERFA `cal2jd`].
fn mjd_of_midnight(year: i32, month: u8, day: u8) -> f64 {
    let (y, m, d) = (i64::from(year), i64::from(month), i64::from(day));
    let my = (m - 14) / 12;
    let iypmy = y + my;
    let mjd =
        (1461 * (iypmy + 4800)) / 4 + (367 * (m - 2 - 12 * my)) / 12 - (3 * ((iypmy + 4900) / 100)) / 4 + d - 2_432_076;
    mjd as f64
}

/// Gregorian calendar date of an integer MJD [inverse of Fliegel & Van Flandern, ERFA `jd2cal`].
fn calendar_of_mjd(mjd: i64) -> (i32, u8, u8) {
    let l0 = mjd + 2_400_001 + 68_569;
    let n = (4 * l0) / 146_097;
    let l1 = l0 - (146_097 * n + 3) / 4;
    let i = (4000 * (l1 + 1)) / 1_461_001;
    let l2 = l1 - (1461 * i) / 4 + 31;
    let k = (80 * l2) / 2447;
    let day = l2 - (2447 * k) / 80;
    let l3 = k / 11;
    let month = k + 2 - 12 * l3;
    let year = 100 * (n - 49) + i + l3;
    (year as i32, month as u8, day as u8)
}

/// SOFA `iauDat` table: (year, month, TAI−UTC in s at the start of that month) for each change
/// [IAU SOFA `dat.c`, release 2023-10-11; values checked against ERFA in
/// `tests/reference/data/ephem_erfa_utc_tai.tsv`].
const DAT_CHANGES: [(i32, u8, f64); 42] = [
    (1960, 1, 1.417_818_0),
    (1961, 1, 1.422_818_0),
    (1961, 8, 1.372_818_0),
    (1962, 1, 1.845_858_0),
    (1963, 11, 1.945_858_0),
    (1964, 1, 3.240_130_0),
    (1964, 4, 3.340_130_0),
    (1964, 9, 3.440_130_0),
    (1965, 1, 3.540_130_0),
    (1965, 3, 3.640_130_0),
    (1965, 7, 3.740_130_0),
    (1965, 9, 3.840_130_0),
    (1966, 1, 4.313_170_0),
    (1968, 2, 4.213_170_0),
    (1972, 1, 10.0),
    (1972, 7, 11.0),
    (1973, 1, 12.0),
    (1974, 1, 13.0),
    (1975, 1, 14.0),
    (1976, 1, 15.0),
    (1977, 1, 16.0),
    (1978, 1, 17.0),
    (1979, 1, 18.0),
    (1980, 1, 19.0),
    (1981, 7, 20.0),
    (1982, 7, 21.0),
    (1983, 7, 22.0),
    (1985, 7, 23.0),
    (1988, 1, 24.0),
    (1990, 1, 25.0),
    (1991, 1, 26.0),
    (1992, 7, 27.0),
    (1993, 7, 28.0),
    (1994, 7, 29.0),
    (1996, 1, 30.0),
    (1997, 7, 31.0),
    (1999, 1, 32.0),
    (2006, 1, 33.0),
    (2009, 1, 34.0),
    (2012, 7, 35.0),
    (2015, 7, 36.0),
    (2017, 1, 37.0),
];

/// SOFA `iauDat` drift terms for the first 14 entries: (reference MJD, rate in s/day)
/// [IAU SOFA `dat.c`]: TAI−UTC = base + (MJD − ref) × rate.
const DAT_DRIFT: [(f64, f64); 14] = [
    (37_300.0, 0.001_296_0),
    (37_300.0, 0.001_296_0),
    (37_300.0, 0.001_296_0),
    (37_665.0, 0.001_123_2),
    (37_665.0, 0.001_123_2),
    (38_761.0, 0.001_296_0),
    (38_761.0, 0.001_296_0),
    (38_761.0, 0.001_296_0),
    (38_761.0, 0.001_296_0),
    (38_761.0, 0.001_296_0),
    (38_761.0, 0.001_296_0),
    (38_761.0, 0.001_296_0),
    (39_126.0, 0.002_592_0),
    (39_126.0, 0.002_592_0),
];

/// TAI−UTC in seconds at a UTC instant given as MJD (UTC clock reading: 0h MJD + seconds/86400),
/// as SOFA `iauDat` computes it. Returns 0 before 1960 (callers refuse those dates).
fn tai_minus_utc_at_mjd(mjd_utc: f64) -> f64 {
    let mut value = 0.0;
    for (i, (y, m, base)) in DAT_CHANGES.iter().enumerate() {
        if mjd_utc >= mjd_of_midnight(*y, *m, 1) {
            value = match DAT_DRIFT.get(i) {
                Some((ref_mjd, rate)) => base + (mjd_utc - ref_mjd) * rate,
                None => *base,
            };
        } else {
            break;
        }
    }
    value
}

/// TAI−UTC in seconds at a UTC calendar instant, with the 1960–1971 drift terms
/// [SOFA `iauDat`]. `seconds_of_day` is the UTC clock reading since 0h.
///
/// Errors for dates before 1960-01-01 (UTC is not defined there). After the last table entry
/// (2017-01-01, 37 s) the last value holds, as in SOFA.
pub fn tai_minus_utc_s(year: i32, month: u8, day: u8, seconds_of_day: f64) -> Result<f64, TimeError> {
    if year < 1960 {
        return Err(TimeError::UtcBefore1960 { year });
    }
    if !seconds_of_day.is_finite() {
        return Err(TimeError::NonFinite { what: "seconds of day", value: seconds_of_day });
    }
    Ok(tai_minus_utc_at_mjd(mjd_of_midnight(year, month, day) + seconds_of_day / SECONDS_PER_DAY))
}

/// TDB seconds past J2000 (2000-01-01 12:00 TDB): the argument of the ephemerides (SPICE's ET).
pub fn tdb_s_past_j2000(epoch: &Epoch) -> f64 {
    epoch.to_tdb_seconds()
}

/// TT seconds past J2000 (2000-01-01 12:00 TT).
pub fn tt_s_past_j2000(epoch: &Epoch) -> f64 {
    epoch.to_tt_since_j2k().to_seconds()
}

/// Julian date in TT as two parts (J2000 = 2451545.0, days since J2000 TT), so that the sum keeps
/// full precision when both parts are passed on.
pub fn jd_tt(epoch: &Epoch) -> (f64, f64) {
    (J2000_JD, tt_s_past_j2000(epoch) / SECONDS_PER_DAY)
}

/// Besselian epoch (years) of `epoch`: B = 1900.0 + (JD_TT − 2415020.31352)/365.242198781
/// [Lieske 1979; ERFA `eraEpb`].
pub fn besselian_epoch(epoch: &Epoch) -> f64 {
    1900.0 + (tt_s_past_j2000(epoch) / SECONDS_PER_DAY - B1900_DAYS_FROM_J2000_TT) / DAYS_PER_TROPICAL_YEAR
}

/// The TT epoch of Besselian epoch `b` (years), e.g. 1950.0 → JD 2433282.42345905 TT
/// [inverse of [`besselian_epoch`]; ERFA `eraEpb2jd`].
pub fn epoch_from_besselian(b: f64) -> Result<Epoch, TimeError> {
    if !b.is_finite() {
        return Err(TimeError::NonFinite { what: "besselian epoch", value: b });
    }
    let days_from_j2000 = B1900_DAYS_FROM_J2000_TT + (b - 1900.0) * DAYS_PER_TROPICAL_YEAR;
    epoch_from_jd(J2000_JD, days_from_j2000, Scale::Tt)
}

/// Julian epoch (years) of `epoch`: J = 2000.0 + (JD_TT − 2451545.0)/365.25 [ERFA `eraEpj`].
pub fn julian_epoch(epoch: &Epoch) -> f64 {
    2000.0 + tt_s_past_j2000(epoch) / SECONDS_PER_DAY / DAYS_PER_JULIAN_YEAR
}

/// The TT epoch of Julian epoch `j` (years) [ERFA `eraEpj2jd`].
pub fn epoch_from_julian_epoch(j: f64) -> Result<Epoch, TimeError> {
    if !j.is_finite() {
        return Err(TimeError::NonFinite { what: "julian epoch", value: j });
    }
    epoch_from_jd(J2000_JD, (j - 2000.0) * DAYS_PER_JULIAN_YEAR, Scale::Tt)
}

/// TAI−UTC in seconds at the instant `epoch` (SOFA table with the 1960–1971 drift terms).
/// Errors before 1960-01-01 UTC.
pub fn tai_minus_utc_at(epoch: &Epoch) -> Result<f64, TimeError> {
    let c = utc_calendar(epoch)?;
    let sod = f64::from(c.hour) * 3600.0 + f64::from(c.minute) * 60.0 + c.second;
    // Inside a leap second (sod ≥ 86400) the value of the day that ends with it applies.
    let sod = sod.min(SECONDS_PER_DAY - 1e-6);
    tai_minus_utc_s(c.year, c.month, c.day, sod)
}

/// UT1 as a two-part Julian date (J2000 = 2451545.0, days since), from UTC (SOFA table) plus
/// `dut1_s` = UT1 − UTC (|dut1| < 0.9 s after 1972; IERS Bulletin A gives it). Errors before 1960.
pub fn jd_ut1(epoch: &Epoch, dut1_s: f64) -> Result<(f64, f64), TimeError> {
    if !dut1_s.is_finite() {
        return Err(TimeError::NonFinite { what: "ut1-utc", value: dut1_s });
    }
    let dat = tai_minus_utc_at(epoch)?;
    let j2000_tai = Epoch::from_gregorian_tai(2000, 1, 1, 12, 0, 0, 0);
    let tai_s = (epoch.to_time_scale(TimeScale::TAI) - j2000_tai).to_seconds();
    Ok((J2000_JD, (tai_s - dat + dut1_s) / SECONDS_PER_DAY))
}

/// A UTC calendar reading (with the pre-1972 drift handled), for printing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UtcCalendar {
    /// Year.
    pub year: i32,
    /// Month 1–12.
    pub month: u8,
    /// Day of month.
    pub day: u8,
    /// Hour 0–23.
    pub hour: u8,
    /// Minute 0–59.
    pub minute: u8,
    /// Seconds 0 ≤ s < 61 (60.x only inside a leap second).
    pub second: f64,
}

impl fmt::Display for UtcCalendar {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{:04}-{:02}-{:02}T{:02}:{:02}:{:06.3} UTC",
            self.year, self.month, self.day, self.hour, self.minute, self.second
        )
    }
}

/// The UTC calendar reading of `epoch`, using the SOFA TAI−UTC table (drift terms included).
/// Errors before 1960. Inverse of parsing a `... UTC` epoch to better than 1 µs.
pub fn utc_calendar(epoch: &Epoch) -> Result<UtcCalendar, TimeError> {
    // TAI seconds since 1960-01-01 00:00 TAI, where the label arithmetic starts.
    let tai_1960 = Epoch::from_gregorian_tai(1960, 1, 1, 0, 0, 0, 0);
    let tai_s = (epoch.to_time_scale(TimeScale::TAI) - tai_1960).to_seconds();
    let mjd_1960 = mjd_of_midnight(1960, 1, 1);
    // UTC = TAI − dat(UTC), solved within one candidate civil day at a time (dat is continuous
    // inside a day); a day accepts readings up to 86400 s plus the positive step that ends it,
    // which is how 23:59:60.x readings arise. Earlier days are tried first.
    let guess = ((tai_s - tai_minus_utc_at_mjd(mjd_1960 + tai_s / SECONDS_PER_DAY)) / SECONDS_PER_DAY).floor();
    let mut found = None;
    for day_index in [guess - 1.0, guess, guess + 1.0] {
        if day_index < 0.0 {
            continue;
        }
        let lo = mjd_1960 + day_index;
        let hi = lo + 1.0 - 1e-9;
        let mut u = tai_s - tai_minus_utc_at_mjd(lo);
        for _ in 0..3 {
            u = tai_s - tai_minus_utc_at_mjd((mjd_1960 + u / SECONDS_PER_DAY).clamp(lo, hi));
        }
        let sod = u - day_index * SECONDS_PER_DAY;
        let step = (tai_minus_utc_at_mjd(lo + 1.0) - tai_minus_utc_at_mjd(hi)).max(0.0);
        // 1 µs of slack (the f64 resolution of `tai_s` is 0.3 µs) on both ends, so that the first
        // instant of a day belongs to it and not to a leap second of the day before.
        if sod >= -1e-6 && sod < SECONDS_PER_DAY + step - 1e-6 {
            found = Some((day_index, sod.max(0.0)));
            break;
        }
    }
    let Some((day_index, sod)) = found else {
        let (year, _, _) = calendar_of_mjd((mjd_1960 + guess.min(-1.0)) as i64);
        return Err(TimeError::UtcBefore1960 { year });
    };
    let (year, month, day) = calendar_of_mjd((mjd_1960 + day_index) as i64);
    let hour = ((sod / 3600.0).floor() as u8).min(23);
    let minute = (((sod - f64::from(hour) * 3600.0) / 60.0).floor() as u8).min(59);
    let second = sod - f64::from(hour) * 3600.0 - f64::from(minute) * 60.0;
    Ok(UtcCalendar { year, month, day, hour, minute, second })
}

#[cfg(test)]
#[path = "time/tests.rs"]
mod tests;
