//! Scalars of a description: a number or a (scaled) named parameter, parsed from the small
//! expression language of the YAML format (`0.2`, `l0`, `-h`, `2*l0`, `pi/2`, `2*pi/3`).

use std::fmt;

/// A number or `scale · parameter`.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A plain number.
    Const(f64),
    /// `scale · name`, a named parameter (symbol).
    Param {
        /// Parameter name.
        name: String,
        /// Constant factor (usually ±1).
        scale: f64,
    },
}

impl Value {
    /// Zero.
    pub const ZERO: Value = Value::Const(0.0);

    /// Evaluate, looking parameters up with `lookup` (unknown ones count as NaN).
    pub fn eval(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> f64 {
        match self {
            Value::Const(c) => *c,
            Value::Param { name, scale } => scale * lookup(name).unwrap_or(f64::NAN),
        }
    }
    /// The parameter name, if any.
    pub fn param(&self) -> Option<&str> {
        match self {
            Value::Const(_) => None,
            Value::Param { name, .. } => Some(name),
        }
    }
    /// Whether this is the constant zero.
    pub fn is_zero(&self) -> bool {
        matches!(self, Value::Const(c) if *c == 0.0)
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Const(c) => write!(f, "{c}"),
            Value::Param { name, scale } if *scale == 1.0 => write!(f, "{name}"),
            Value::Param { name, scale } if *scale == -1.0 => write!(f, "-{name}"),
            Value::Param { name, scale } => write!(f, "{scale}*{name}"),
        }
    }
}

/// Parse `[-]NUMBER`, `[-][NUMBER*]NAME[/NUMBER]`, with `pi` as the constant π.
/// Returns a message on failure.
pub fn parse_value(text: &str) -> Result<Value, String> {
    let s: String = text.chars().filter(|c| !c.is_whitespace()).collect();
    if s.is_empty() {
        return Err("empty value".into());
    }
    let (neg, body) = match s.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, s.strip_prefix('+').unwrap_or(&s)),
    };
    let sign = if neg { -1.0 } else { 1.0 };
    let (body, divisor) = match body.rsplit_once('/') {
        Some((b, d)) => (b, parse_number(d)?),
        None => (body, 1.0),
    };
    if divisor == 0.0 {
        return Err(format!("division by zero in `{text}`"));
    }
    let mut scale = sign / divisor;
    let mut name: Option<&str> = None;
    for factor in body.split('*') {
        if factor.is_empty() {
            return Err(format!("malformed value `{text}`"));
        }
        if factor.eq_ignore_ascii_case("pi") || factor == "π" {
            scale *= std::f64::consts::PI;
        } else if ["nan", "inf", "infinity"].contains(&factor.to_ascii_lowercase().as_str()) {
            return Err(format!("`{text}` is not a finite number"));
        } else if let Ok(n) = parse_number(factor) {
            scale *= n;
        } else if is_identifier(factor) {
            if name.is_some() {
                return Err(format!(
                    "`{text}`: a value may name one parameter only (products of parameters are not supported)"
                ));
            }
            name = Some(factor);
        } else {
            return Err(format!("malformed value `{text}`"));
        }
    }
    if !scale.is_finite() {
        return Err(format!("`{text}` is not a finite number"));
    }
    Ok(match name {
        Some(n) => Value::Param {
            name: n.to_string(),
            scale,
        },
        None => Value::Const(scale),
    })
}

fn parse_number(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{s}` is not a finite number"))
    }
}

/// Identifiers: a letter or `_` (any Unicode letter, so `θ0` works), then letters, digits, `_`.
pub(crate) fn is_identifier(s: &str) -> bool {
    let mut cs = s.chars();
    match cs.next() {
        Some(c) if c.is_alphabetic() || c == '_' => {}
        _ => return false,
    }
    cs.all(|c| c.is_alphanumeric() || c == '_')
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn parses_table_1_values() {
        assert_eq!(parse_value("0.2"), Ok(Value::Const(0.2)));
        assert_eq!(parse_value("pi/2"), Ok(Value::Const(PI / 2.0)));
        assert_eq!(parse_value("2*pi/3"), Ok(Value::Const(2.0 * PI / 3.0)));
        assert_eq!(
            parse_value("-h"),
            Ok(Value::Param {
                name: "h".into(),
                scale: -1.0
            })
        );
        assert_eq!(
            parse_value("2 * l0"),
            Ok(Value::Param {
                name: "l0".into(),
                scale: 2.0
            })
        );
        assert!(parse_value("l0*l1").is_err());
        assert!(parse_value("1/0").is_err());
        assert!(parse_value("nan").is_err());
        assert!(parse_value("").is_err());
        assert!(parse_value("3x").is_err());
    }
}
