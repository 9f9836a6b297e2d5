//! The varied inputs of a campaign: their distributions and grids, checked, and each run's
//! draw.
//!
//! A run's value of a key comes from its own generator, ChaCha20 seeded with
//! SHA-256("host-sim campaign" ‖ campaign seed ‖ run index ‖ key) (integers little-endian):
//! it depends on nothing else (not the thread that runs it, the shard, the other keys or
//! their order), so any run can be replayed alone. Grid keys take the run's point of the
//! grid instead: the cartesian product of every grid key's values, keys in alphabetical
//! order with the last varying fastest, run `i` at point `i mod points`.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use serde::Deserialize;
use sha2::{Digest, Sha256};
use toml::Value;

/// One `[vary]` entry as written: exactly one distribution, optionally `scale`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VaryFile {
    /// `[min, max]`: uniform real numbers.
    pub uniform: Option<[f64; 2]>,
    /// `{ mean, std_dev }`: normal.
    pub normal: Option<NormalFile>,
    /// `[min, max]`: uniform integers, both ends included.
    pub integer: Option<[i64; 2]>,
    /// Values, one drawn per run with equal probability.
    pub choice: Option<Vec<Value>>,
    /// Values the runs go through (the grid, see the module).
    pub grid: Option<Vec<Value>>,
    /// `true`: a fresh seed (an integer 0 ..= 2³² − 1) per run.
    pub seed: Option<bool>,
    /// The drawn number multiplies the file's value (every value, with `[*]`) instead of
    /// replacing it.
    #[serde(default)]
    pub scale: bool,
}

/// `normal = { mean = .., std_dev = .. }`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalFile {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (≥ 0).
    pub std_dev: f64,
}

/// A checked distribution.
#[derive(Clone, Debug, PartialEq)]
pub enum Dist {
    /// Uniform in [min, max).
    Uniform {
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
    /// Normal (Box-Muller).
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        std_dev: f64,
    },
    /// Uniform integers in [min, max].
    Integer {
        /// Lower end.
        min: i64,
        /// Upper end.
        max: i64,
    },
    /// One of the values.
    Choice(Vec<Value>),
    /// The grid's values.
    Grid(Vec<Value>),
    /// A fresh seed.
    Seed,
}

/// A checked `[vary]` entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    /// The key (as written).
    pub key: String,
    /// The distribution.
    pub dist: Dist,
    /// Multiply instead of replace.
    pub scale: bool,
}

fn finite(what: &str, values: &[f64]) -> Result<(), String> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(format!(
            "{what}: every number must be finite, got {values:?}"
        ))
    }
}

fn values(what: &str, list: Vec<Value>) -> Result<Vec<Value>, String> {
    if list.is_empty() {
        return Err(format!("{what}: needs at least one value"));
    }
    for v in &list {
        if let Value::Float(x) = v {
            finite(what, &[*x])?;
        }
        if matches!(v, Value::Table(_) | Value::Array(_)) {
            return Err(format!(
                "{what}: values must be numbers, strings or booleans"
            ));
        }
    }
    Ok(list)
}

impl Vary {
    /// Checks one entry.
    ///
    /// # Errors
    /// Not exactly one distribution, min > max, a non-finite number, a negative standard
    /// deviation, an empty list, `seed = false`, or `scale` on something not numeric.
    pub fn check(key: &str, file: VaryFile) -> Result<Self, String> {
        let mut found = Vec::new();
        if let Some([min, max]) = file.uniform {
            finite("uniform", &[min, max])?;
            if min > max {
                return Err(format!("uniform: min {min} > max {max}"));
            }
            found.push(Dist::Uniform { min, max });
        }
        if let Some(n) = file.normal {
            finite("normal", &[n.mean, n.std_dev])?;
            if n.std_dev < 0.0 {
                return Err(format!("normal: std_dev {} < 0", n.std_dev));
            }
            found.push(Dist::Normal {
                mean: n.mean,
                std_dev: n.std_dev,
            });
        }
        if let Some([min, max]) = file.integer {
            if min > max {
                return Err(format!("integer: min {min} > max {max}"));
            }
            found.push(Dist::Integer { min, max });
        }
        if let Some(list) = file.choice {
            found.push(Dist::Choice(values("choice", list)?));
        }
        if let Some(list) = file.grid {
            found.push(Dist::Grid(values("grid", list)?));
        }
        match file.seed {
            Some(true) => found.push(Dist::Seed),
            Some(false) => return Err("seed: write `seed = true` or leave it out".to_owned()),
            None => {}
        }
        if found.len() != 1 {
            return Err(format!(
                "needs exactly one of uniform, normal, integer, choice, grid, seed (found {})",
                found.len()
            ));
        }
        let dist = found.remove(0);
        if file.scale {
            let numeric = |list: &[Value]| {
                list.iter()
                    .all(|v| matches!(v, Value::Float(_) | Value::Integer(_)))
            };
            let ok = match &dist {
                Dist::Uniform { .. } | Dist::Normal { .. } | Dist::Integer { .. } => true,
                Dist::Choice(l) | Dist::Grid(l) => numeric(l),
                Dist::Seed => false,
            };
            if !ok {
                return Err("scale: needs a numeric distribution".to_owned());
            }
        }
        Ok(Self {
            key: key.to_owned(),
            dist,
            scale: file.scale,
        })
    }

    /// Grid points of this key (1 if it is not a grid).
    pub fn points(&self) -> u64 {
        match &self.dist {
            Dist::Grid(l) => l.len() as u64,
            _ => 1,
        }
    }

    /// The value of run `run`, whose grid index for this key is `grid_index`.
    pub fn draw(&self, campaign_seed: u64, run: u64, grid_index: u64) -> Value {
        let mut rng = run_rng(campaign_seed, run, &self.key);
        match &self.dist {
            Dist::Uniform { min, max } => {
                let u: f64 = rng.random();
                Value::Float(min + (max - min) * u)
            }
            Dist::Normal { mean, std_dev } => {
                // Box-Muller; u1 in (0, 1] so the logarithm is finite.
                let u1 = 1.0 - rng.random::<f64>();
                let u2: f64 = rng.random();
                let z = libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(std::f64::consts::TAU * u2);
                Value::Float(mean + std_dev * z)
            }
            Dist::Integer { min, max } => Value::Integer(rng.random_range(*min..=*max)),
            Dist::Choice(list) => {
                let i = rng.random_range(0..list.len());
                list.get(i).cloned().unwrap_or(Value::Boolean(false))
            }
            Dist::Grid(list) => usize::try_from(grid_index)
                .ok()
                .and_then(|i| list.get(i))
                .cloned()
                .unwrap_or(Value::Boolean(false)),
            Dist::Seed => Value::Integer(i64::from(rng.random::<u32>())),
        }
    }
}

/// The generator of `key` in run `run` (see the module).
fn run_rng(campaign_seed: u64, run: u64, key: &str) -> ChaCha20Rng {
    let mut h = Sha256::new();
    h.update(b"host-sim campaign");
    h.update(campaign_seed.to_le_bytes());
    h.update(run.to_le_bytes());
    h.update(key.as_bytes());
    ChaCha20Rng::from_seed(h.finalize().into())
}

/// The grid index of each key of `vary` for run `run` (0 for keys that are not grids).
pub fn grid_indices(vary: &[Vary], run: u64) -> Vec<u64> {
    let mut rest = run % grid_points(vary);
    let mut out = vec![0; vary.len()];
    for (slot, v) in out.iter_mut().zip(vary).rev() {
        let n = v.points();
        *slot = rest % n;
        rest /= n;
    }
    out
}

/// Points of the whole grid (1 without grid keys).
pub fn grid_points(vary: &[Vary]) -> u64 {
    vary.iter()
        .map(Vary::points)
        .fold(1, u64::saturating_mul)
        .max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(text: &str) -> VaryFile {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn a_draw_depends_only_on_the_campaign_seed_the_run_and_the_key() {
        let v = Vary::check("a", file("uniform = [1.0, 2.0]")).unwrap();
        let w = Vary::check("b", file("uniform = [1.0, 2.0]")).unwrap();
        assert_eq!(v.draw(7, 417, 0), v.draw(7, 417, 0));
        assert_ne!(v.draw(7, 417, 0), v.draw(7, 418, 0));
        assert_ne!(v.draw(7, 417, 0), v.draw(8, 417, 0));
        assert_ne!(v.draw(7, 417, 0), w.draw(7, 417, 0));
        for run in 0..200 {
            let x = v.draw(7, run, 0).as_float().unwrap();
            assert!((1.0..2.0).contains(&x), "{x}");
        }
    }

    #[test]
    fn a_normal_draw_has_about_its_mean_and_standard_deviation() {
        let v = Vary::check("m", file("normal = { mean = 30.0, std_dev = 0.5 }")).unwrap();
        let xs: Vec<f64> = (0..4000)
            .map(|r| v.draw(1, r, 0).as_float().unwrap())
            .collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        assert!((mean - 30.0).abs() < 0.03, "{mean}");
        assert!((var.sqrt() - 0.5).abs() < 0.03, "{}", var.sqrt());
    }

    #[test]
    fn grids_form_the_cartesian_product_with_the_last_key_fastest() {
        let a = Vary::check("a", file("grid = [1, 2]")).unwrap();
        let b = Vary::check("b", file("grid = [10, 20, 30]")).unwrap();
        let u = Vary::check("c", file("seed = true")).unwrap();
        let vary = [a, b, u];
        assert_eq!(grid_points(&vary), 6);
        let points: Vec<Vec<u64>> = (0..7).map(|r| grid_indices(&vary, r)).collect();
        assert_eq!(points[0], [0, 0, 0]);
        assert_eq!(points[1], [0, 1, 0]);
        assert_eq!(points[3], [1, 0, 0]);
        assert_eq!(points[5], [1, 2, 0]);
        assert_eq!(points[6], [0, 0, 0]);
        assert_eq!(vary[1].draw(0, 5, points[5][1]), Value::Integer(30));
    }

    #[test]
    fn bad_distributions_are_refused_with_what_is_wrong() {
        let cases = [
            ("uniform = [2.0, 1.0]", "min 2 > max 1"),
            ("uniform = [0.0, inf]", "finite"),
            ("normal = { mean = nan, std_dev = 1.0 }", "finite"),
            ("normal = { mean = 0.0, std_dev = -1.0 }", "std_dev -1 < 0"),
            ("integer = [3, 1]", "min 3 > max 1"),
            ("choice = []", "at least one"),
            ("seed = false", "seed = true"),
            ("uniform = [0.0, 1.0]\nseed = true", "exactly one"),
            ("scale = true", "exactly one"),
            ("choice = [\"a\"]\nscale = true", "numeric"),
        ];
        for (text, want) in cases {
            let err = Vary::check("k", file(text)).unwrap_err();
            assert!(err.contains(want), "{text}: {err}");
        }
    }
}
