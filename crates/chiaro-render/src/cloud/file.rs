//! A point cloud as `bake3d()` writes it and `texture3d()`, point-based `occlusion()` and
//! `indirectdiffuse()` and `chiaro ptviewer` read it.
//!
//! The file is Chiaro's own: the line `chiaro point cloud 1`, a line `channels` followed by
//! each channel's type and name (`channels float _area color _radiosity`), then the number
//! of points (a 64-bit little-endian integer) and each point as little-endian 32-bit
//! floats: its position, its unit normal, its radius, then its channels' values in the
//! order the second line gives them. Positions and normals are in the space the bake
//! named (`"coordsystem"`, `world` unless it said otherwise).

use std::path::Path;

/// The first line of a point cloud file.
const HEADER: &[u8] = b"chiaro point cloud 1\n";

/// The floats of a point before its channels: position, normal, radius.
pub const FIXED: usize = 7;

/// What a channel holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    Float,
    Color,
    Point,
    Vector,
    Normal,
}

impl Type {
    pub fn named(name: &str) -> Option<Type> {
        Some(match name {
            "float" => Type::Float,
            "color" => Type::Color,
            "point" => Type::Point,
            "vector" => Type::Vector,
            "normal" => Type::Normal,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Type::Float => "float",
            Type::Color => "color",
            Type::Point => "point",
            Type::Vector => "vector",
            Type::Normal => "normal",
        }
    }

    pub fn comps(self) -> usize {
        match self {
            Type::Float => 1,
            _ => 3,
        }
    }
}

/// One of the values each point of a cloud carries.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Channel {
    pub name: String,
    pub kind: Type,
}

/// The names of `channels`, for messages: "none" for none.
pub fn names(channels: &[Channel]) -> String {
    let names: Vec<&str> = channels.iter().map(|c| c.name.as_str()).collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// The points of a cloud, each `stride()` floats.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cloud {
    pub channels: Vec<Channel>,
    pub data: Vec<f32>,
}

impl Cloud {
    /// The floats of one point.
    pub fn stride(&self) -> usize {
        FIXED + self.channels.iter().map(|c| c.kind.comps()).sum::<usize>()
    }

    pub fn len(&self) -> usize {
        self.data.len() / self.stride()
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The floats of each point.
    pub fn points(&self) -> std::slice::ChunksExact<'_, f32> {
        self.data.chunks_exact(self.stride())
    }

    /// Where channel `name`'s value starts in a point, and its type.
    pub fn channel(&self, name: &str) -> Option<(usize, Type)> {
        let mut at = FIXED;
        for c in &self.channels {
            if c.name == name {
                return Some((at, c.kind));
            }
            at += c.kind.comps();
        }
        None
    }

    fn header(&self) -> Vec<u8> {
        let mut text = String::from_utf8_lossy(HEADER).into_owned();
        text.push_str("channels");
        for c in &self.channels {
            text.push_str(&format!(" {} {}", c.kind.name(), c.name));
        }
        text.push('\n');
        text.into_bytes()
    }

    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let bytes = crate::floatfile::framed(
            &self.header(),
            self.len(),
            self.stride(),
            self.data.iter().copied(),
        );
        std::fs::write(path, bytes)
    }

    pub fn read(path: &Path) -> Result<Cloud, String> {
        let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
        let rest = bytes
            .strip_prefix(HEADER)
            .ok_or("it is not a Chiaro point cloud")?;
        let end = rest
            .iter()
            .position(|b| *b == b'\n')
            .ok_or("it ends in its list of channels")?;
        let line = std::str::from_utf8(&rest[..end]).map_err(|_| "its channels are not text")?;
        let mut words = line.split_whitespace();
        if words.next() != Some("channels") {
            return Err("its second line is not its `channels`".into());
        }
        let words: Vec<&str> = words.collect();
        if !words.len().is_multiple_of(2) {
            return Err("its channels are not pairs of a type and a name".into());
        }
        let channels = words
            .chunks_exact(2)
            .map(|w| {
                Type::named(w[0])
                    .map(|kind| Channel {
                        name: w[1].to_owned(),
                        kind,
                    })
                    .ok_or_else(|| format!("its channel `{}` has no type Chiaro knows", w[1]))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut cloud = Cloud {
            channels,
            data: Vec::new(),
        };
        cloud.data = crate::floatfile::records(&rest[end + 1..], cloud.stride(), "points")?;
        Ok(cloud)
    }

    /// The cloud as an ASCII PLY file: each point a vertex with its normal, its radius and
    /// its channels (a triple's components as `name_0`, `name_1`, `name_2`; a colour's as
    /// `red`, `green`, `blue` too where it is the first colour, as point-cloud viewers show
    /// them).
    pub fn ply(&self) -> String {
        let mut names: Vec<String> = ["x", "y", "z", "nx", "ny", "nz", "radius"]
            .map(String::from)
            .to_vec();
        let first_colour = self.channels.iter().position(|c| c.kind == Type::Color);
        for (i, c) in self.channels.iter().enumerate() {
            let name = c.name.trim_start_matches('_');
            match c.kind {
                Type::Float => names.push(name.to_owned()),
                _ if Some(i) == first_colour => {
                    names.extend(["red", "green", "blue"].map(String::from))
                }
                _ => names.extend((0..3).map(|k| format!("{name}_{k}"))),
            }
        }
        let mut text = format!(
            "ply\nformat ascii 1.0\ncomment Chiaro point cloud\nelement vertex {}\n",
            self.len()
        );
        for name in &names {
            text.push_str(&format!("property float {name}\n"));
        }
        text.push_str("end_header\n");
        for point in self.points() {
            let words: Vec<String> = point.iter().map(|x| x.to_string()).collect();
            text.push_str(&words.join(" "));
            text.push('\n');
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cloud() -> Cloud {
        Cloud {
            channels: vec![
                Channel {
                    name: "_area".into(),
                    kind: Type::Float,
                },
                Channel {
                    name: "_radiosity".into(),
                    kind: Type::Color,
                },
            ],
            data: (0..22).map(|x| x as f32).collect(),
        }
    }

    #[test]
    fn a_cloud_written_reads_back_with_its_channels() {
        let dir = std::env::temp_dir().join(format!("chiaro-cloud-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.ptc");
        let c = cloud();
        assert_eq!((c.stride(), c.len()), (11, 2));
        c.write(&path).unwrap();
        assert_eq!(Cloud::read(&path).unwrap(), c);
        assert_eq!(c.channel("_radiosity"), Some((8, Type::Color)));
        assert_eq!(c.channel("Cs"), None);
        std::fs::write(&path, b"chiaro point cloud 1\nchannels float\n").unwrap();
        assert!(Cloud::read(&path).unwrap_err().contains("pairs"));
        std::fs::write(&path, b"chiaro photon map 1\n").unwrap();
        assert!(Cloud::read(&path)
            .unwrap_err()
            .contains("not a Chiaro point cloud"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_ply_names_every_float_of_a_point() {
        let ply = cloud().ply();
        assert!(ply.contains("element vertex 2\n"));
        assert_eq!(ply.matches("property float").count(), 11);
        assert!(ply.contains("property float area\nproperty float red\n"));
        assert!(ply.ends_with("11 12 13 14 15 16 17 18 19 20 21\n"));
    }
}
