//! PRMan's trace sets: a primitive's groups (`Attribute "grouping" "membership"`) and the
//! rays cast into a subset of them (`trace(..., "subset", "a,b")`), which meet only the
//! members. Each group takes three bits of the tree's ray masks above the kinds of rays
//! (`TRACE`, `SHADOW`, `CAMERA`, `DIFFUSE`, `PHOTON`): one its members have where reflection rays
//! meet them, one where shadow rays do, one where diffuse rays do. A ray of a subset carries the bits of its groups for its kind,
//! so it meets a member the rays of its kind meet, and nothing else.

use super::{CAMERA, DIFFUSE, PHOTON, SHADOW, TRACE};
use crate::reyes::Primitive;

/// The lowest bit of the groups' masks: the one above the kinds of rays.
const FIRST: u32 = (TRACE | SHADOW | CAMERA | DIFFUSE | PHOTON).ilog2() + 1;

/// The most groups the masks have bits for.
pub(crate) const MOST: usize = ((32 - FIRST) / 3) as usize;

/// The groups of a frame's primitives, in the order of their bits.
#[derive(Default)]
pub(crate) struct TraceSets {
    names: Vec<String>,
    /// Groups past `MOST`, whose subsets meet nothing.
    pub dropped: Vec<String>,
}

impl TraceSets {
    /// The groups the primitives are members of, sorted by name.
    pub fn of(prims: &[Primitive<'_>]) -> TraceSets {
        let mut names: Vec<String> = prims
            .iter()
            .flat_map(|p| p.attributes.groups.iter().cloned())
            .collect();
        names.sort_unstable();
        names.dedup();
        let dropped = names.split_off(names.len().min(MOST));
        TraceSets { names, dropped }
    }

    /// The bits a primitive met by the rays of `kinds` has for its groups.
    pub fn bits(&self, prim: &Primitive<'_>, kinds: u32) -> u32 {
        prim.attributes
            .groups
            .iter()
            .filter_map(|g| self.names.iter().position(|n| n == g))
            .fold(0, |bits, g| bits | self.of_group(g, kinds))
    }

    /// The mask of rays of `kind` (`TRACE`, `SHADOW` or `DIFFUSE`) cast into `subset`: groups apart
    /// by commas or spaces. A group no primitive is a member of adds nothing.
    pub fn subset(&self, subset: &str, kind: u32) -> u32 {
        subset
            .split([',', ' ', '\t'])
            .filter_map(|name| self.names.iter().position(|n| n == name.trim()))
            .fold(0, |bits, g| bits | self.of_group(g, kind))
    }

    fn of_group(&self, g: usize, kinds: u32) -> u32 {
        let at = FIRST + 3 * g as u32;
        (if kinds & TRACE != 0 { 1 << at } else { 0 })
            | (if kinds & SHADOW != 0 { 2 << at } else { 0 })
            | (if kinds & DIFFUSE != 0 { 4 << at } else { 0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_group_has_its_own_bits_above_the_kinds_of_rays() {
        let sets = TraceSets {
            names: vec!["glass".into(), "walls".into()],
            dropped: Vec::new(),
        };
        let kinds = TRACE | SHADOW | CAMERA | DIFFUSE;
        let glass = sets.subset("glass", TRACE);
        let walls = sets.subset("walls", TRACE);
        assert_eq!(glass & kinds, 0);
        assert_eq!(glass & walls, 0);
        assert_eq!(sets.subset("glass, walls", TRACE), glass | walls);
        assert_eq!(sets.subset("glass", SHADOW) & glass, 0, "shadows apart");
        assert_eq!(
            sets.subset("glass", DIFFUSE) & glass,
            0,
            "diffuse rays apart"
        );
        assert_eq!(sets.subset("lamps", TRACE), 0, "no members");
        assert!(
            FIRST + 3 * MOST as u32 <= 32,
            "the last group's bits in the mask"
        );
    }
}
