//! Reading a user-supplied bottom layer (`simulate --bottom FILE.csv`): the
//! floor centres `x,y` of the first layer, one sphere a line.
//!
//! The file is comma-separated with an optional header. With a header, the
//! columns named `x` and `y` are used (so a pack CSV `x,y,z,r,rule` works too);
//! without one, the first two columns. Blank lines and lines starting with `#`
//! are skipped. Whether the centres fit the box and do not overlap is the
//! core's to check.

use std::path::Path;

use crate::errors::CliError;

/// Reads floor centres from a CSV file.
///
/// # Errors
/// An unreadable file, a header without `x` and `y`, a short line, a field
/// that is not a finite number, or no centre at all; messages name the line.
pub fn read_floor(path: &Path) -> Result<Vec<[f64; 2]>, CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::Other(format!("{}: {e}", path.display())))?;
    parse_floor(&text).map_err(|(line, message)| CliError::Other(format!("{}:{line}: {message}", path.display())))
}

/// Parses floor centres; errors are `(line, message)`.
fn parse_floor(text: &str) -> Result<Vec<[f64; 2]>, (usize, String)> {
    let mut columns: Option<[usize; 2]> = None;
    let mut centres = Vec::new();
    let mut last = 0;
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        last = number;
        let line = line.trim().trim_start_matches('\u{feff}');
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if columns.is_none() {
            let (found, header) = detect_columns(&fields, line).map_err(|m| (number, m))?;
            columns = Some(found);
            if header {
                continue;
            }
        }
        let [cx, cy] = columns.unwrap_or([0, 1]);
        let field = |k: usize, name: &str| -> Result<f64, (usize, String)> {
            let token = fields.get(k).ok_or_else(|| (number, format!("column {name} is missing")))?;
            match token.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err((number, format!("column {name}: '{token}' is not a finite number"))),
                Err(_) => Err((number, format!("column {name}: '{token}' is not a number"))),
            }
        };
        centres.push([field(cx, "x")?, field(cy, "y")?]);
    }
    if centres.is_empty() {
        return Err((last.max(1), "the file holds no floor centre (expected lines 'x,y')".to_owned()));
    }
    Ok(centres)
}

/// The columns of x and y, and whether the first line is a header (its
/// first field is not a number).
fn detect_columns(fields: &[&str], line: &str) -> Result<([usize; 2], bool), String> {
    let header = fields.first().is_some_and(|f| f.parse::<f64>().is_err());
    if !header {
        return Ok(([0, 1], false));
    }
    let find = |name: &str| fields.iter().position(|f| f.eq_ignore_ascii_case(name));
    match (find("x"), find("y")) {
        (Some(x), Some(y)) => Ok(([x, y], true)),
        _ => Err(format!("the header '{line}' has no 'x' and 'y' columns")),
    }
}

#[cfg(test)]
mod tests {
    use super::parse_floor;

    #[test]
    fn reads_with_and_without_header() {
        assert_eq!(parse_floor("0.3,0.3\n# note\n\n0.9, 0.3\n").unwrap(), vec![[0.3, 0.3], [0.9, 0.3]]);
        assert_eq!(parse_floor("x,y,z,r\n1,2,0.3,0.3\n").unwrap(), vec![[1.0, 2.0]]);
        assert_eq!(parse_floor("r,Y,X\n0.3,2,1\n").unwrap(), vec![[1.0, 2.0]]);
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(parse_floor("x,y\n1,2\n3\n").unwrap_err().0, 3);
        assert!(parse_floor("x,y\n1,nan\n").unwrap_err().1.contains("not a finite number"));
        assert!(parse_floor("a,b\n1,2\n").unwrap_err().1.contains("no 'x' and 'y'"));
        assert!(parse_floor("x,y\n1,abc\n").unwrap_err().1.contains("'abc' is not a number"));
        assert!(parse_floor("").is_err());
        assert!(parse_floor("x,y\n").is_err());
    }
}
