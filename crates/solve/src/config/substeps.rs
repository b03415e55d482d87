//! `substeps`: a count of RK4 sub-steps per segment, or `"auto"`, the fewest that keep the
//! integration stable (a passive prosthesis's stiff foot needs short steps), and never
//! fewer than the default 4.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The default count, and the floor of `"auto"`.
pub const DEFAULT_SUBSTEPS: usize = 4;

/// RK4 sub-steps per segment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Substeps {
    /// This many.
    Count(usize),
    /// The fewest stable ones for the problem, at least [`DEFAULT_SUBSTEPS`].
    Auto,
}

impl Default for Substeps {
    fn default() -> Self {
        Substeps::Count(DEFAULT_SUBSTEPS)
    }
}

impl Substeps {
    /// The count, given the fewest stable sub-steps of the problem.
    pub fn resolve(self, fewest: usize) -> usize {
        match self {
            Substeps::Count(n) => n,
            Substeps::Auto => fewest.max(DEFAULT_SUBSTEPS),
        }
    }

    /// The count when it is given, not `"auto"`.
    pub fn count(self) -> Option<usize> {
        match self {
            Substeps::Count(n) => Some(n),
            Substeps::Auto => None,
        }
    }
}

impl Serialize for Substeps {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Substeps::Count(n) => s.serialize_u64(*n as u64),
            Substeps::Auto => s.serialize_str("auto"),
        }
    }
}

impl<'de> Deserialize<'de> for Substeps {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Count(u64),
            Word(String),
        }
        match Raw::deserialize(d).map_err(|_| {
            serde::de::Error::custom("expected a whole number of sub-steps or \"auto\"")
        })? {
            Raw::Count(n) => Ok(Substeps::Count(n as usize)),
            Raw::Word(w) if w == "auto" => Ok(Substeps::Auto),
            Raw::Word(w) => Err(serde::de::Error::custom(format!(
                "\"{w}\": expected a whole number of sub-steps or \"auto\""
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize, Serialize)]
    struct Doc {
        substeps: Substeps,
    }

    #[test]
    fn a_count_or_auto_reads_and_writes_back() {
        for (text, want) in [
            ("substeps = 7", Substeps::Count(7)),
            ("substeps = \"auto\"", Substeps::Auto),
        ] {
            let doc: Doc = toml::from_str(text).unwrap();
            assert_eq!(doc.substeps, want);
            let back: Doc = toml::from_str(&toml::to_string(&doc).unwrap()).unwrap();
            assert_eq!(back.substeps, want);
        }
        for bad in ["substeps = \"many\"", "substeps = -2", "substeps = 2.5"] {
            let err = toml::from_str::<Doc>(bad).err().expect(bad).to_string();
            assert!(err.contains("\"auto\""), "{bad}: {err}");
        }
    }

    #[test]
    fn auto_takes_the_fewest_stable_count_but_never_fewer_than_the_default() {
        assert_eq!(Substeps::Auto.resolve(1), DEFAULT_SUBSTEPS);
        assert_eq!(Substeps::Auto.resolve(18), 18);
        assert_eq!(Substeps::Count(2).resolve(18), 2);
    }
}
