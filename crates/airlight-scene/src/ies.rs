//! IES photometric files (ANSI/IES LM-63-1995, -2002, -2019; the 1991
//! `IESNA91` header too), type C photometry, to an axially symmetric
//! [`Profile::Tabulated`](airlight_core::Profile::Tabulated)
//! (conventions.md section 3).
//!
//! The format: a first line naming the standard (`IESNA:LM-63-2002`,
//! `IES:LM-63-2019`, `IESNA:LM-63-1995`, `IESNA91`; absent in 1986 files),
//! keyword lines (`[TEST] ...`), a `TILT=` line, and then numbers separated by
//! blanks or commas, wrapped across lines at will:
//!
//! ```text
//! [TILT=INCLUDE: geometry  n  n tilt angles  n multipliers]
//! lamps  lumens/lamp  candela-multiplier  n_vertical  n_horizontal  photometric-type  units  width  length  height
//! ballast-factor  ballast-lamp-factor (1995) or future-use (2002, 2019)  input-watts
//! n_vertical vertical angles    n_horizontal horizontal angles
//! n_horizontal x n_vertical candelas (one run of n_vertical per horizontal angle)
//! ```
//!
//! What is made of it: `I(theta) = multiplier * ballast * (1995: ballast-lamp
//! factor) * mean over phi of cd(theta, phi)`, the mean by the trapezoid rule
//! over the horizontal angles given (a file with one horizontal angle is
//! symmetric; 0-90, 0-180 and 0-360 files average over their quadrant, half or
//! full circle, which by the symmetry LM-63 implies for them is the full
//! circle's mean). TILT=INCLUDE data are read and checked, not applied (the
//! light is at its photometered orientation); `TILT=<file>` is refused. Only
//! type C (photometric type 1) is accepted.
//!
//! Every error names the file and the line: `lamp.ies:14: ...`. (Every
//! number read is finite, so the comparisons below need no NaN care.)

use std::fmt;

/// A parsed file: the vertical angles and the horizontally averaged
/// candelas, multipliers applied.
#[derive(Clone, Debug, PartialEq)]
pub struct Ies {
    /// Which standard the first line names (`"LM-63-1986"` when there is none).
    pub standard: &'static str,
    /// Vertical angles, degrees, increasing.
    pub vertical: Vec<f64>,
    /// Horizontal angles, degrees, increasing.
    pub horizontal: Vec<f64>,
    /// `multiplier * ballast factors * mean_phi cd(theta, phi)` at each vertical angle.
    pub candela: Vec<f64>,
}

/// A malformed file: its name, the line (1-based) and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct IesError {
    /// The file's name as given.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for IesError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.file, self.line, self.message)
    }
}

impl std::error::Error for IesError {}

/// The most numbers a file may hold (a 1-degree, 5-degree-azimuth full web
/// has 181 x 73 = 13213 candelas).
pub const MAX_VALUES: usize = 1 << 20;

struct Tokens<'a> {
    file: &'a str,
    items: Vec<(&'a str, usize)>,
    pos: usize,
    last_line: usize,
}

impl<'a> Tokens<'a> {
    fn err(&self, line: usize, message: String) -> IesError {
        IesError {
            file: self.file.to_string(),
            line,
            message,
        }
    }
    fn next(&mut self, what: &str) -> Result<(f64, usize), IesError> {
        let Some(&(s, line)) = self.items.get(self.pos) else {
            return Err(self.err(self.last_line, format!("the file ends before {what}")));
        };
        self.pos += 1;
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok((v, line)),
            _ => Err(self.err(line, format!("{what}: expected a finite number, found `{}`", clip(s)))),
        }
    }
    fn count(&mut self, what: &str, max: usize) -> Result<(usize, usize), IesError> {
        let (v, line) = self.next(what)?;
        if v.fract() != 0.0 || v < 1.0 || v > max as f64 {
            return Err(self.err(line, format!("{what}: expected a whole number in 1..={max}, found {v}")));
        }
        Ok((v as usize, line))
    }
    fn list(&mut self, n: usize, what: &str) -> Result<Vec<(f64, usize)>, IesError> {
        self.list_named(n, |k| format!("{what} {}", k + 1))
    }
    fn list_named(&mut self, n: usize, name: impl Fn(usize) -> String) -> Result<Vec<(f64, usize)>, IesError> {
        (0..n).map(|k| self.next(&name(k))).collect()
    }
}

fn clip(s: &str) -> String {
    s.chars().take(40).collect()
}

/// Parses an IES file's text; `file` names it in errors.
pub fn parse(file: &str, text: &str) -> Result<Ies, IesError> {
    let err = |line: usize, message: String| IesError {
        file: file.to_string(),
        line,
        message,
    };
    let lines: Vec<&str> = text.lines().collect();
    if lines.is_empty() {
        return Err(err(1, "empty file".into()));
    }
    let first = lines[0].trim_start_matches('\u{feff}').trim();
    let standard = match first.to_ascii_uppercase().as_str() {
        "IESNA:LM-63-1995" => "LM-63-1995",
        "IESNA:LM-63-2002" => "LM-63-2002",
        "IES:LM-63-2019" | "IESNA:LM-63-2019" => "LM-63-2019",
        "IESNA91" => "LM-63-1991",
        s if s.starts_with('[') || s.starts_with("TILT") => "LM-63-1986",
        _ => {
            return Err(err(
                1,
                format!(
                    "not an IES file: the first line is `{}`, expected IESNA:LM-63-2002, IES:LM-63-2019, IESNA:LM-63-1995, IESNA91 or a keyword",
                    clip(first)
                ),
            ))
        }
    };
    // keywords up to the TILT line
    let start = if standard == "LM-63-1986" { 0 } else { 1 };
    let mut tilt_line = None;
    for (k, l) in lines.iter().enumerate().skip(start) {
        let t = l.trim();
        if t.to_ascii_uppercase().starts_with("TILT") {
            tilt_line = Some(k);
            break;
        }
        if !(t.is_empty() || t.starts_with('[')) && standard != "LM-63-1986" && standard != "LM-63-1991" {
            return Err(err(
                k + 1,
                format!(
                    "expected a keyword line `[KEYWORD] ...` or `TILT=`, found `{}`",
                    clip(t)
                ),
            ));
        }
    }
    let Some(tl) = tilt_line else {
        return Err(err(lines.len(), "no `TILT=` line".into()));
    };
    let tilt_text = lines[tl].trim();
    let tilt = tilt_text
        .split_once('=')
        .map(|(_, v)| v.trim().to_ascii_uppercase())
        .ok_or_else(|| {
            err(
                tl + 1,
                format!("expected `TILT=NONE` or `TILT=INCLUDE`, found `{}`", clip(tilt_text)),
            )
        })?;
    let mut items = Vec::new();
    for (k, l) in lines.iter().enumerate().skip(tl + 1) {
        for s in l
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
        {
            if items.len() >= MAX_VALUES {
                return Err(err(k + 1, format!("more than {MAX_VALUES} numbers")));
            }
            items.push((s, k + 1));
        }
    }
    let mut tk = Tokens {
        file,
        items,
        pos: 0,
        last_line: lines.len(),
    };
    match tilt.as_str() {
        "NONE" => {}
        "INCLUDE" => {
            let (g, line) = tk.next("the TILT lamp-to-luminaire geometry")?;
            if !(g == 1.0 || g == 2.0 || g == 3.0) {
                return Err(tk.err(
                    line,
                    format!("TILT lamp-to-luminaire geometry: expected 1, 2 or 3, found {g}"),
                ));
            }
            let (n, _) = tk.count("the number of TILT angles", 10_000)?;
            let angles = tk.list(n, "TILT angle")?;
            for w in angles.windows(2) {
                if w[1].0 <= w[0].0 {
                    return Err(tk.err(
                        w[1].1,
                        format!("TILT angles must increase (found {} after {})", w[1].0, w[0].0),
                    ));
                }
            }
            for (v, line) in tk.list(n, "TILT multiplying factor")? {
                if v < 0.0 {
                    return Err(tk.err(line, format!("TILT multiplying factor: must be >= 0, found {v}")));
                }
            }
        }
        _ => {
            return Err(err(
                tl + 1,
                format!(
                    "TILT={}: only TILT=NONE and TILT=INCLUDE are supported (a separate tilt file is not read)",
                    clip(tilt_text.split_once('=').map_or("", |x| x.1.trim()))
                ),
            ))
        }
    }
    let (lamps, line) = tk.next("the number of lamps")?;
    if lamps < 0.0 {
        return Err(tk.err(line, format!("number of lamps: must be >= 0, found {lamps}")));
    }
    tk.next("the lumens per lamp")?;
    let (multiplier, line) = tk.next("the candela multiplier")?;
    if multiplier <= 0.0 {
        return Err(tk.err(line, format!("candela multiplier: must be > 0, found {multiplier}")));
    }
    let (nv, _) = tk.count("the number of vertical angles", 100_000)?;
    let (nh, _) = tk.count("the number of horizontal angles", 100_000)?;
    if nv * nh > MAX_VALUES {
        return Err(tk.err(tk.last_line, format!("{nv} x {nh} candelas: more than {MAX_VALUES}")));
    }
    let (ptype, line) = tk.next("the photometric type")?;
    if ptype != 1.0 {
        let name = match ptype as i64 {
            2 => "type B",
            3 => "type A",
            _ => "not a photometric type",
        };
        return Err(tk.err(
            line,
            format!("photometric type {ptype} ({name}): only type C (1) is supported"),
        ));
    }
    let (units, line) = tk.next("the units type")?;
    if !(units == 1.0 || units == 2.0) {
        return Err(tk.err(
            line,
            format!("units type: expected 1 (feet) or 2 (meters), found {units}"),
        ));
    }
    for what in ["the luminous opening's width", "its length", "its height"] {
        tk.next(what)?;
    }
    let (ballast, line) = tk.next("the ballast factor")?;
    if ballast <= 0.0 {
        return Err(tk.err(line, format!("ballast factor: must be > 0, found {ballast}")));
    }
    let (second, line) = tk.next("the ballast-lamp photometric factor (future use since 2002)")?;
    let blp = if standard == "LM-63-1995" || standard == "LM-63-1991" || standard == "LM-63-1986" {
        if second <= 0.0 {
            return Err(tk.err(
                line,
                format!("ballast-lamp photometric factor: must be > 0, found {second}"),
            ));
        }
        second
    } else {
        1.0
    };
    tk.next("the input watts")?;
    let vertical = tk.list(nv, "vertical angle")?;
    for (k, &(a, line)) in vertical.iter().enumerate() {
        if !(0.0..=180.0).contains(&a) {
            return Err(tk.err(
                line,
                format!("vertical angle {}: must lie in [0, 180], found {a}", k + 1),
            ));
        }
        if k > 0 && a <= vertical[k - 1].0 {
            return Err(tk.err(
                line,
                format!(
                    "vertical angle {}: must increase (found {a} after {})",
                    k + 1,
                    vertical[k - 1].0
                ),
            ));
        }
    }
    let horizontal = tk.list(nh, "horizontal angle")?;
    for (k, &(a, line)) in horizontal.iter().enumerate() {
        if !(0.0..=360.0).contains(&a) {
            return Err(tk.err(
                line,
                format!("horizontal angle {}: must lie in [0, 360], found {a}", k + 1),
            ));
        }
        if k > 0 && a <= horizontal[k - 1].0 {
            return Err(tk.err(
                line,
                format!(
                    "horizontal angle {}: must increase (found {a} after {})",
                    k + 1,
                    horizontal[k - 1].0
                ),
            ));
        }
    }
    let mut cd = vec![0.0; nv];
    let span = horizontal[nh - 1].0 - horizontal[0].0;
    let mut prev: Vec<f64> = Vec::new();
    for j in 0..nh {
        let run = tk.list_named(nv, |k| {
            format!(
                "candela value at horizontal angle {} ({}), vertical angle {} ({})",
                j + 1,
                horizontal[j].0,
                k + 1,
                vertical[k].0
            )
        })?;
        for &(v, line) in &run {
            if v < 0.0 {
                return Err(tk.err(line, format!("candela value: must be >= 0, found {v}")));
            }
        }
        let run: Vec<f64> = run.iter().map(|x| x.0).collect();
        if nh == 1 {
            cd.copy_from_slice(&run);
        } else if j > 0 {
            let w = (horizontal[j].0 - horizontal[j - 1].0) / span;
            for i in 0..nv {
                cd[i] += 0.5 * w * (prev[i] + run[i]);
            }
        }
        prev = run;
    }
    if let Some(&(s, line)) = tk.items.get(tk.pos) {
        return Err(tk.err(
            line,
            format!("unexpected `{}` after the {} candela values", clip(s), nv * nh),
        ));
    }
    let factor = multiplier * ballast * blp;
    let candela: Vec<f64> = cd.iter().map(|v| v * factor).collect();
    if candela.iter().any(|v| !v.is_finite()) {
        return Err(tk.err(tk.last_line, "the candelas times the multipliers overflow".into()));
    }
    Ok(Ies {
        standard,
        vertical: vertical.iter().map(|x| x.0).collect(),
        horizontal: horizontal.iter().map(|x| x.0).collect(),
        candela,
    })
}

impl Ies {
    /// The core profile: `scale` times the averaged candelas.
    pub fn profile(&self, scale: f64) -> Result<airlight_core::Profile, airlight_core::ParamError> {
        airlight_core::Profile::tabulated(&self.vertical, &self.candela, scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const FILE_2002: &str = "IESNA:LM-63-2002\n[TEST] 1\n[MANUFAC] airlight\nTILT=NONE\n1 1000 2.0 4 1 1 2 0.1 0.1 0.0\n1.0 1.0 50\n0 30 60 90\n0\n100 80, 20\n0\n";

    #[test]
    fn reads_a_2002_file_with_wrapped_numbers() {
        let f = parse("a.ies", FILE_2002).unwrap();
        assert_eq!(f.standard, "LM-63-2002");
        assert_eq!(f.vertical, [0.0, 30.0, 60.0, 90.0]);
        assert_eq!(f.candela, [200.0, 160.0, 40.0, 0.0]);
        let p = f.profile(0.01).unwrap();
        assert!((p.eval(1.0) - 2.0).abs() < 1e-15);
    }

    #[test]
    fn averages_horizontal_angles_by_the_trapezoid_rule() {
        let text = "IESNA:LM-63-1995\nTILT=INCLUDE\n1\n3\n0 45 90\n1 0.9 0.8\n1 1000 1 2 3 1 1 0 0 0\n1 0.5 10\n0 90\n0 30 90\n10 0  20 0  40 0\n";
        let f = parse("b.ies", text).unwrap();
        // trapezoid over [0, 90]: (30 (10+20)/2 + 60 (20+40)/2)/90 = 25; ballast-lamp factor 0.5
        assert_eq!(f.standard, "LM-63-1995");
        assert!((f.candela[0] - 12.5).abs() < 1e-12, "{:?}", f.candela);
    }

    #[test]
    fn errors_name_file_and_line() {
        let bad = FILE_2002.replace("100 80, 20", "100 8x0, 20");
        let e = parse("lamp.ies", &bad).unwrap_err();
        assert_eq!((e.file.as_str(), e.line), ("lamp.ies", 9));
        assert!(e.to_string().starts_with("lamp.ies:9: "), "{e}");
        let e = parse("lamp.ies", &FILE_2002.replace(" 1 1 2 0.1", " 1 3 2 0.1")).unwrap_err();
        assert_eq!(e.line, 5);
        assert!(e.message.contains("type A"), "{e}");
        let e = parse("lamp.ies", &FILE_2002.replace("0 30 60 90", "0 30 20 90")).unwrap_err();
        assert_eq!(e.line, 7);
        let e = parse("lamp.ies", &FILE_2002.replace("TILT=NONE", "TILT=lamp.tlt")).unwrap_err();
        assert_eq!(e.line, 4);
        let e = parse("lamp.ies", &FILE_2002.replace("100 80, 20\n0\n", "100 80")).unwrap_err();
        assert!(e.message.contains("ends before"), "{e}");
        let e = parse("lamp.ies", &format!("{FILE_2002}7\n")).unwrap_err();
        assert_eq!(e.line, 11);
        let e = parse("lamp.ies", "hello\n").unwrap_err();
        assert_eq!(e.line, 1);
        assert_eq!(parse("lamp.ies", "").unwrap_err().line, 1);
        let e = parse("lamp.ies", "IESNA:LM-63-2002\n[TEST]\n").unwrap_err();
        assert!(e.message.contains("TILT"), "{e}");
    }

    #[test]
    fn crlf_and_2019_header() {
        let text = FILE_2002
            .replace("IESNA:LM-63-2002", "IES:LM-63-2019")
            .replace('\n', "\r\n");
        assert_eq!(parse("c.ies", &text).unwrap().standard, "LM-63-2019");
    }

    #[test]
    fn sample_files_read_and_build_profiles() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/ies/");
        for (name, standard, nh) in [
            ("street_lantern.ies", "LM-63-2002", 9),
            ("narrow_spot.ies", "LM-63-1995", 1),
            ("wall_washer.ies", "LM-63-2019", 13),
        ] {
            let text = std::fs::read_to_string(format!("{dir}{name}")).unwrap();
            let f = parse(name, &text).unwrap();
            assert_eq!((f.standard, f.horizontal.len()), (standard, nh), "{name}");
            let p = f.profile(1e-3).unwrap();
            // the peak of the averaged table is the profile's maximum at the knots
            let peak = f.candela.iter().fold(0.0f64, |a, b| a.max(*b));
            assert!(peak > 0.0);
            let at_knots = f
                .vertical
                .iter()
                .map(|a| p.eval(a.to_radians().cos()))
                .fold(0.0f64, f64::max);
            assert!((at_knots - 1e-3 * peak).abs() <= 1e-12 * peak, "{name}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]
        /// Arbitrary text never panics.
        #[test]
        fn no_panic_on_arbitrary_text(s in "\\PC{0,400}") {
            let _ = parse("x.ies", &s);
        }
        /// Mutations of a valid file (a byte replaced, a token cut) never panic,
        /// and any error names a line of the file.
        #[test]
        fn no_panic_on_mutated_files(pos in 0usize..200, c in proptest::char::any(), cut in 0usize..200) {
            let mut s: Vec<char> = FILE_2002.chars().collect();
            let p = pos % s.len();
            s[p] = c;
            let s: String = s.into_iter().collect();
            let s = &s[..s.char_indices().nth(cut % s.chars().count()).map_or(s.len(), |x| x.0)];
            if let Err(e) = parse("x.ies", s) {
                prop_assert!(e.line >= 1 && e.line <= s.lines().count().max(1));
            }
        }
    }
}
