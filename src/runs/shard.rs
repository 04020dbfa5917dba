//! Which share of a study's independent runs a shard holds.

/// Shard `index` (1-based) of `count`: the units whose index ≡ index − 1 (mod count).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

/// A `--shard` value that is not K/N with 1 ≤ K ≤ N.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{0}` is not a shard: give K/N with 1 ≤ K ≤ N, e.g. 3/8")]
pub struct NotAShard(pub String);

impl std::str::FromStr for Shard {
    type Err = NotAShard;
    /// `K/N` with 1 ≤ K ≤ N.
    fn from_str(s: &str) -> Result<Self, NotAShard> {
        let bad = || NotAShard(s.to_string());
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) =
            (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// The part file's name.
    pub fn file_name(&self) -> String {
        format!("part-{}-of-{}.json", self.index, self.count)
    }

    /// Whether unit `index` (0-based) is this shard's.
    pub fn holds(&self, index: usize) -> bool {
        index % self.count == self.index - 1
    }
}
