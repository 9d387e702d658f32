//! Parsing `--vary KEY=v1,v2,…` and expanding the cartesian product of a case's variants.

use serde_json::Value;

/// One `--vary`: a JSON pointer (or the shorthand `resolution`) and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub key: String,
    pub values: Vec<Value>,
}

/// One variant: the case JSON and the value of every varied key.
#[derive(Debug, Clone)]
pub struct Variant {
    pub index: usize,
    pub params: Vec<(String, Value)>,
    pub case: Value,
}

/// Splits `a,b,{"c":1,"d":2}` at top-level commas.
fn split_top(s: &str) -> Vec<String> {
    let (mut out, mut cur, mut depth, mut quoted) = (vec![], String::new(), 0i32, false);
    for ch in s.chars() {
        match ch {
            '"' => quoted = !quoted,
            '{' | '[' if !quoted => depth += 1,
            '}' | ']' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                out.push(std::mem::take(&mut cur));
                continue;
            }
            _ => {}
        }
        cur.push(ch);
    }
    out.push(cur);
    out
}

/// Parses `KEY=v1,v2,…`. A value is JSON if it parses as JSON, else a string (so
/// `/sph/kernel=cubic_spline,quintic_spline` needs no quotes).
pub fn parse_vary(arg: &str) -> Result<Vary, String> {
    let (key, values) = arg
        .split_once('=')
        .ok_or_else(|| format!("--vary {arg:?}: expected KEY=v1,v2,…"))?;
    let key = key.trim().to_string();
    if key != "resolution" && !key.starts_with('/') {
        return Err(format!(
            "--vary {arg:?}: the key must be a JSON pointer (/sph/kernel) or `resolution`"
        ));
    }
    let values: Vec<Value> = split_top(values)
        .into_iter()
        .map(|v| {
            let v = v.trim();
            serde_json::from_str(v).unwrap_or_else(|_| Value::String(v.to_string()))
        })
        .collect();
    if values.is_empty() || values.iter().any(|v| v == &Value::String(String::new())) {
        return Err(format!("--vary {arg:?}: empty value"));
    }
    if key == "resolution"
        && !values
            .iter()
            .all(|v| v.as_f64().is_some_and(|r| r > 0.0 && r.is_finite()))
    {
        return Err(format!(
            "--vary {arg:?}: resolution factors must be positive numbers"
        ));
    }
    Ok(Vary { key, values })
}

/// Sets `pointer` in `case` to `value`, creating missing object members on the way.
fn set(case: &mut Value, pointer: &str, value: Value) -> Result<(), String> {
    let mut node = case;
    let parts: Vec<String> = pointer
        .split('/')
        .skip(1)
        .map(|p| p.replace("~1", "/").replace("~0", "~"))
        .collect();
    let Some((last, path)) = parts.split_last() else {
        return Err(format!("{pointer}: cannot replace the whole case"));
    };
    for p in path {
        node = match node {
            Value::Object(map) => map
                .entry(p.clone())
                .or_insert_with(|| Value::Object(Default::default())),
            Value::Array(items) => {
                let i: usize = p
                    .parse()
                    .map_err(|_| format!("{pointer}: {p:?} is not an array index"))?;
                items
                    .get_mut(i)
                    .ok_or_else(|| format!("{pointer}: index {i} out of range"))?
            }
            _ => {
                return Err(format!(
                    "{pointer}: {p:?} is inside a value that is not an object"
                ))
            }
        };
    }
    match node {
        Value::Object(map) => {
            map.insert(last.clone(), value);
        }
        Value::Array(items) => {
            let i: usize = last
                .parse()
                .map_err(|_| format!("{pointer}: {last:?} is not an array index"))?;
            *items
                .get_mut(i)
                .ok_or_else(|| format!("{pointer}: index {i} out of range"))? = value;
        }
        _ => return Err(format!("{pointer}: the parent is not an object")),
    }
    Ok(())
}

/// Refines every block's spacing by `factor` (2 halves the spacing).
fn refine(case: &mut Value, factor: f64) -> Result<(), String> {
    let blocks = case["particles"]
        .as_array_mut()
        .ok_or("the case has no particles array")?;
    for b in blocks {
        let s = b["spacing"]
            .as_f64()
            .ok_or("a block without a numeric spacing")?;
        b["spacing"] = Value::from(s / factor);
    }
    Ok(())
}

/// Every combination of the `varies` applied to `base`, in odometer order (first key slowest).
pub fn expand(base: &Value, varies: &[Vary]) -> Result<Vec<Variant>, String> {
    let total: usize = varies.iter().map(|v| v.values.len()).product();
    let mut out = Vec::with_capacity(total);
    for index in 0..total {
        let mut case = base.clone();
        let mut params = vec![];
        let mut rest = index;
        let mut picks = vec![0; varies.len()];
        for (k, v) in varies.iter().enumerate().rev() {
            picks[k] = rest % v.values.len();
            rest /= v.values.len();
        }
        for (v, &pick) in varies.iter().zip(&picks) {
            let value = v.values[pick].clone();
            if v.key == "resolution" {
                refine(&mut case, value.as_f64().unwrap_or(1.0))?;
            } else {
                set(&mut case, &v.key, value.clone())?;
            }
            params.push((v.key.clone(), value));
        }
        if let Some(name) = case["name"].as_str() {
            case["name"] = Value::from(format!("{name}-v{index:03}"));
        }
        out.push(Variant {
            index,
            params,
            case,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn values_split_at_top_level_commas_and_parse_as_json_or_strings() {
        let v = parse_vary(r#"/physics/viscosity={"monaghan1992":{"alpha":1,"beta":2}},"none""#)
            .unwrap();
        assert_eq!(
            v.values,
            vec![
                json!({"monaghan1992": {"alpha": 1, "beta": 2}}),
                json!("none")
            ]
        );
        let k = parse_vary("/sph/kernel=cubic_spline,quintic_spline").unwrap();
        assert_eq!(
            k.values,
            vec![json!("cubic_spline"), json!("quintic_spline")]
        );
        assert!(parse_vary("sph/kernel=x").is_err());
        assert!(parse_vary("resolution=1,-2").is_err());
        assert!(parse_vary("/a=").is_err());
    }

    #[test]
    fn the_product_covers_every_combination() {
        let base =
            json!({"name": "c", "particles": [{"spacing": 0.1}, {"spacing": 0.2}], "sph": {}});
        let varies = vec![
            parse_vary("resolution=1,2").unwrap(),
            parse_vary("/sph/eta=1.0,1.2,1.4").unwrap(),
        ];
        let vs = expand(&base, &varies).unwrap();
        assert_eq!(vs.len(), 6);
        assert_eq!(vs[5].case["particles"][1]["spacing"], json!(0.1));
        assert_eq!(vs[5].case["sph"]["eta"], json!(1.4));
        assert_eq!(vs[1].case["sph"]["eta"], json!(1.2));
        assert_eq!(vs[1].case["particles"][0]["spacing"], json!(0.1));
        assert_eq!(vs[4].case["name"], json!("c-v004"));
        // Missing members are created on the way.
        let vs = expand(&base, &[parse_vary("/time/cfl=0.1").unwrap()]).unwrap();
        assert_eq!(vs[0].case["time"]["cfl"], json!(0.1));
    }
}
