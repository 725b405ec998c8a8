//! Reading a reference trajectory's CSV file: the header `time,pos1,pos2,vel1,vel2,tau1,tau2`,
//! optionally followed by `K11,K12,K13,K14,K21,K22,K23,K24,k1,k2` (the dfki double-pendulum
//! platform's format), then one sample a line at increasing times. Errors name the file, the
//! line and the column.

use crate::scene::limits;
use std::path::Path;
use underarm_control::lqr::{FileGains, Reference};

/// The columns every file has.
const STATE: [&str; 7] = ["time", "pos1", "pos2", "vel1", "vel2", "tau1", "tau2"];
/// The optional gain columns after them.
const GAINS: [&str; 10] = [
    "K11", "K12", "K13", "K14", "K21", "K22", "K23", "K24", "k1", "k2",
];

/// Reads `path` (blank lines skipped).
pub(super) fn read(path: &Path) -> Result<Reference, String> {
    let text = limits::read_text(path, limits::MAX_TABLE_BYTES)?;
    let at = |line: usize| format!("{}:{line}", path.display());
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let header: Vec<String> = match lines.next() {
        Some((_, h)) => h.split(',').map(|c| c.trim().to_string()).collect(),
        None => return Err(format!("{}: the file is empty", at(1))),
    };
    let with_gains: Vec<&str> = STATE.iter().chain(&GAINS).copied().collect();
    let gains = if header == STATE {
        false
    } else if header == with_gains {
        true
    } else {
        return Err(format!(
            "{}: expected the header `{}`, optionally followed by `,{}`; got `{}`",
            at(1),
            STATE.join(","),
            GAINS.join(","),
            header.join(",")
        ));
    };
    let mut r = Reference {
        gains: gains.then(Vec::new),
        ..Reference::default()
    };
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != header.len() {
            return Err(format!(
                "{}: expected {} columns, got {}",
                at(i + 1),
                header.len(),
                cells.len()
            ));
        }
        let mut v = Vec::with_capacity(cells.len());
        for (c, cell) in cells.iter().enumerate() {
            match cell.parse::<f64>() {
                Ok(x) if x.is_finite() => v.push(x),
                _ => {
                    return Err(format!(
                        "{}: column {} (`{}`): expected a finite number, got `{cell}`",
                        at(i + 1),
                        c + 1,
                        header[c]
                    ));
                }
            }
        }
        if let Some(&last) = r.t.last()
            && v[0] <= last
        {
            return Err(format!(
                "{}: column 1 (`time`): expected a time after {last}, got {}",
                at(i + 1),
                v[0]
            ));
        }
        r.t.push(v[0]);
        r.x.push([v[1], v[2], v[3], v[4]]);
        r.tau.push([v[5], v[6]]);
        if let Some(g) = &mut r.gains {
            g.push(FileGains {
                k_matrix: [[v[7], v[8], v[9], v[10]], [v[11], v[12], v[13], v[14]]],
                k: [v[15], v[16]],
            });
        }
    }
    if r.t.is_empty() {
        return Err(format!("{}: no samples after the header", at(1)));
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_text(name: &str, text: &str) -> Result<Reference, String> {
        let dir = std::env::temp_dir().join(format!("underarm-trajectory-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let r = read(&path);
        std::fs::remove_file(&path).unwrap();
        r.map_err(|e| e.replace(&dir.display().to_string(), "<dir>"))
    }

    #[test]
    fn reads_both_layouts() {
        let r = read_text(
            "a.csv",
            "time,pos1,pos2,vel1,vel2,tau1,tau2\n0,0,0,0,0,1,0\n\n0.1,0.1,0.2,1,2,0.5,0\n",
        )
        .unwrap();
        assert_eq!(r.t, vec![0.0, 0.1]);
        assert_eq!(r.x[1], [0.1, 0.2, 1.0, 2.0]);
        assert_eq!(r.tau[0], [1.0, 0.0]);
        assert!(r.gains.is_none());
        let r = read_text(
            "b.csv",
            "time,pos1,pos2,vel1,vel2,tau1,tau2,K11,K12,K13,K14,K21,K22,K23,K24,k1,k2\n\
             0,0,0,0,0,1,0,1,2,3,4,5,6,7,8,9,10\n",
        )
        .unwrap();
        let g = r.gains.unwrap()[0];
        assert_eq!(g.k_matrix, [[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]]);
        assert_eq!(g.k, [9.0, 10.0]);
    }

    #[test]
    fn errors_name_the_file_line_and_column() {
        let h = "time,pos1,pos2,vel1,vel2,tau1,tau2\n";
        for (text, want) in [
            ("t,tau\n0,1\n", "<dir>/c.csv:1: expected the header"),
            (
                &format!("{h}0,0,0,0,0,1,0\n0.1,0,x,0,0,1,0\n") as &str,
                "<dir>/c.csv:3: column 3 (`pos2`): expected a finite number, got `x`",
            ),
            (
                &format!("{h}0,0,0,0,0,1\n"),
                "<dir>/c.csv:2: expected 7 columns, got 6",
            ),
            (
                &format!("{h}0,0,0,0,0,1,0\n0,0,0,0,0,1,0\n"),
                "<dir>/c.csv:3: column 1 (`time`): expected a time after 0, got 0",
            ),
            (h, "<dir>/c.csv:1: no samples after the header"),
        ] {
            let e = read_text("c.csv", text).unwrap_err();
            assert!(e.starts_with(want), "{e}");
        }
    }
}
