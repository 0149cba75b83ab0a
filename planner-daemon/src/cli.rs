//! Small parsers shared by the command-line tools (`plan`, the daemons, `montecarlo`).

use ipc_types::Point2;

/// Parses `"x,y"` into a point; both numbers must be finite.
pub fn parse_point(s: &str) -> Result<Point2, String> {
    let v = parse_vector(s)?;
    match v.as_slice() {
        [x, y] => Ok(Point2::new(*x, *y)),
        _ => Err(format!("expected two numbers 'x,y', got '{s}'")),
    }
}

/// Parses a comma-separated list of finite numbers.
pub fn parse_vector(s: &str) -> Result<Vec<f64>, String> {
    s.split(',')
        .map(|part| {
            let part = part.trim();
            match part.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(format!("'{part}' is not a finite number (in '{s}')")),
                Err(_) => Err(format!("'{part}' is not a number (in '{s}')")),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_point_accepts_negative_and_spaces() {
        assert_eq!(parse_point("-4.5, -2.5").unwrap(), Point2::new(-4.5, -2.5));
    }

    #[test]
    fn parse_point_rejects_bad_input() {
        assert!(parse_point("1").is_err());
        assert!(parse_point("1,2,3").is_err());
        assert!(parse_point("1,nan").is_err());
        assert!(parse_point("a,b").unwrap_err().contains("'a'"));
    }
}
