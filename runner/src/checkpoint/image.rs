//! A state as named values in memory ([`StateImage`]), and the engine's visitors that fill one
//! from a simulation ([`Capture`]) and a simulation from one ([`Restore`]).

use sph_engine::checkpoint::StateVisitor;
use sph_engine::EngineError;

/// One named value of a state.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Count(u64),
    /// `width` reals per particle.
    Reals {
        width: usize,
        data: Vec<f64>,
    },
    Indices(Vec<u32>),
}

impl Value {
    /// The kind's name in a checkpoint's header.
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Real(_) => "real",
            Value::Count(_) => "count",
            Value::Reals { .. } => "reals",
            Value::Indices(_) => "indices",
        }
    }
}

/// Named values in the order they were visited.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StateImage {
    pub values: Vec<(String, Value)>,
}

impl StateImage {
    pub fn get(&self, name: &str) -> Option<&Value> {
        self.values.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    pub fn push(&mut self, name: &str, value: Value) {
        self.values.push((name.to_string(), value));
    }

    /// Payload bytes (what the arrays and numbers take in a checkpoint file).
    pub fn bytes(&self) -> usize {
        self.values
            .iter()
            .map(|(_, v)| match v {
                Value::Real(_) | Value::Count(_) => 8,
                Value::Reals { data, .. } => 8 * data.len(),
                Value::Indices(d) => 4 * d.len(),
            })
            .sum()
    }

    pub fn real(&self, name: &str) -> Result<f64, String> {
        match self.get(name) {
            Some(Value::Real(x)) => Ok(*x),
            other => Err(missing(name, "real", other)),
        }
    }

    pub fn count(&self, name: &str) -> Result<u64, String> {
        match self.get(name) {
            Some(Value::Count(x)) => Ok(*x),
            other => Err(missing(name, "count", other)),
        }
    }

    pub fn reals(&self, name: &str) -> Result<&[f64], String> {
        match self.get(name) {
            Some(Value::Reals { data, .. }) => Ok(data),
            other => Err(missing(name, "reals", other)),
        }
    }
}

fn missing(name: &str, kind: &str, found: Option<&Value>) -> String {
    match found {
        None => format!("the checkpoint has no `{name}`"),
        Some(v) => format!("`{name}` is {} in the checkpoint, not {kind}", v.kind()),
    }
}

/// Copies every visited value into an image.
#[derive(Debug, Default)]
pub struct Capture {
    pub image: StateImage,
}

impl StateVisitor for Capture {
    fn real(&mut self, name: &str, value: &mut f64) -> Result<(), EngineError> {
        self.image.push(name, Value::Real(*value));
        Ok(())
    }
    fn count(&mut self, name: &str, value: &mut u64) -> Result<(), EngineError> {
        self.image.push(name, Value::Count(*value));
        Ok(())
    }
    fn reals(
        &mut self,
        name: &str,
        width: usize,
        values: &mut Vec<f64>,
    ) -> Result<(), EngineError> {
        self.image.push(
            name,
            Value::Reals {
                width,
                data: values.clone(),
            },
        );
        Ok(())
    }
    fn indices(&mut self, name: &str, values: &mut Vec<u32>) -> Result<(), EngineError> {
        self.image.push(name, Value::Indices(values.clone()));
        Ok(())
    }
}

/// Fills every visited value from an image. `exact`: every value the simulation visits must be
/// in the image, of its kind and width (a restart); otherwise a value the image lacks, or
/// holds at another length, keeps the simulation's own (a branch whose case enables a term its
/// source did not).
#[derive(Debug)]
pub struct Restore<'a> {
    pub image: &'a StateImage,
    pub exact: bool,
    /// Names the simulation visited, so that a caller can tell which of the image's went unused.
    pub visited: Vec<String>,
}

impl<'a> Restore<'a> {
    pub fn new(image: &'a StateImage, exact: bool) -> Self {
        Restore {
            image,
            exact,
            visited: Vec::new(),
        }
    }

    /// The image's value of `name`, or `None` when a lenient restore may keep its own.
    fn take(&mut self, name: &str, kind: &str) -> Result<Option<&'a Value>, EngineError> {
        self.visited.push(name.to_string());
        match self.image.get(name) {
            Some(v) if v.kind() == kind => Ok(Some(v)),
            None if !self.exact => Ok(None),
            found => Err(EngineError::InvalidScene(format!(
                "checkpoint: {}",
                missing(name, kind, found)
            ))),
        }
    }
}

impl StateVisitor for Restore<'_> {
    fn real(&mut self, name: &str, value: &mut f64) -> Result<(), EngineError> {
        if let Some(Value::Real(x)) = self.take(name, "real")? {
            *value = *x;
        }
        Ok(())
    }
    fn count(&mut self, name: &str, value: &mut u64) -> Result<(), EngineError> {
        if let Some(Value::Count(x)) = self.take(name, "count")? {
            *value = *x;
        }
        Ok(())
    }
    fn reals(
        &mut self,
        name: &str,
        width: usize,
        values: &mut Vec<f64>,
    ) -> Result<(), EngineError> {
        if let Some(Value::Reals { width: w, data }) = self.take(name, "reals")? {
            if *w != width {
                return Err(EngineError::InvalidScene(format!(
                    "checkpoint: `{name}` has {w} reals per particle, the case {width}"
                )));
            }
            // A branch keeps its own array where its case allocates it otherwise (a field the
            // source's numerics did not keep, or kept where the branch's do not).
            if self.exact || data.len() == values.len() {
                values.clone_from(data);
            }
        }
        Ok(())
    }
    fn indices(&mut self, name: &str, values: &mut Vec<u32>) -> Result<(), EngineError> {
        if let Some(Value::Indices(d)) = self.take(name, "indices")? {
            if self.exact || d.len() == values.len() {
                values.clone_from(d);
            }
        }
        Ok(())
    }
}
