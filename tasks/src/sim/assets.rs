//! The typed prop catalogue (`assets/objects.toml`): shape, mass, look, category and role of
//! every object a task places.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};
use spp_benchmark::UnknownName;
use thiserror::Error;

use rapier3d::math::Pose;

use super::body_spec::{BodyKind, BodySpec};
use super::render::Material;
use super::shapes::Shape;

/// What a prop is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Role {
    /// An object to pick and place.
    Pickable,
    /// A container to place objects into.
    Receptacle,
    /// Background furniture (All-OoD distractors, houses).
    Furniture,
}

/// One primitive of a prop. The prop's origin is its bottom centre; `offset` places the
/// part's bottom centre, so the part's centre is `offset + (0, 0, half height)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// The primitive.
    #[serde(flatten)]
    pub shape: Shape,
    /// Offset of the part's bottom centre from the prop's origin.
    #[serde(default)]
    pub offset: [f32; 3],
}

impl Part {
    /// The part's centre relative to the prop's origin.
    pub fn centre(&self) -> [f32; 3] {
        let h = self.shape.half_extents()[2];
        [self.offset[0], self.offset[1], self.offset[2] + h]
    }
}

/// A prop of the catalogue.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Prop {
    /// Unique name (`red apple`).
    pub name: String,
    /// Category (`apple`), e.g. an ObjectNav goal category.
    pub category: String,
    /// Role.
    pub role: Role,
    /// Mass in kg.
    pub mass: f32,
    /// Look.
    pub material: Material,
    /// Primitive parts (a compound for containers with walls).
    pub parts: Vec<Part>,
}

impl Prop {
    /// Min and max corners of the prop's bounding box, relative to its origin.
    fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for part in &self.parts {
            let (c, h) = (part.centre(), part.shape.half_extents());
            for i in 0..3 {
                lo[i] = lo[i].min(c[i] - h[i]);
                hi[i] = hi[i].max(c[i] + h[i]);
            }
        }
        (lo, hi)
    }

    /// Half extents of the prop's bounding box (x, y, z), about its centre.
    pub fn half_extents(&self) -> [f32; 3] {
        let (lo, hi) = self.bounds();
        [0, 1, 2].map(|i| (hi[i] - lo[i]) / 2.0)
    }

    /// Centre of the bounding box relative to the prop's origin (its bottom centre).
    pub fn centre(&self) -> [f32; 3] {
        let (lo, hi) = self.bounds();
        [0, 1, 2].map(|i| (hi[i] + lo[i]) / 2.0)
    }

    /// Radius of the prop's footprint: the circle around its centre that covers it from above.
    pub fn footprint_radius(&self) -> f32 {
        let h = self.half_extents();
        h[0].hypot(h[1])
    }

    /// A physics body of the prop whose origin is the prop's bounding-box centre, placed at
    /// `pose`, with its mass spread uniformly over its parts.
    pub fn body_spec(&self, kind: BodyKind, pose: Pose, tag: u32) -> BodySpec {
        let centre = self.centre();
        let volume: f32 = self.parts.iter().map(|p| p.shape.volume()).sum();
        let mut spec = BodySpec::new(kind, self.parts[0].shape, pose, tag);
        spec.shapes = self
            .parts
            .iter()
            .map(|p| {
                let c = p.centre();
                let local = glam::Vec3::new(c[0] - centre[0], c[1] - centre[1], c[2] - centre[2]);
                (p.shape, Pose::from_translation(local))
            })
            .collect();
        spec.density = self.mass / volume.max(1e-9);
        spec
    }
}

/// A malformed catalogue entry.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{file}: prop {entry}: {message}")]
pub struct CatalogueError {
    /// File name.
    pub file: String,
    /// The entry's name (or its index when it has none).
    pub entry: String,
    /// What is wrong.
    pub message: String,
}

/// The catalogue: props by name.
#[derive(Clone, Debug, PartialEq)]
pub struct Catalogue {
    props: Vec<Prop>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    prop: Vec<toml::Table>,
}

const BUILTIN: &str = include_str!("../../assets/objects.toml");

impl Catalogue {
    /// The catalogue shipped with spp-bench.
    pub fn builtin() -> Self {
        Self::parse("assets/objects.toml", BUILTIN)
            .expect("the shipped catalogue is valid (tested)")
    }

    /// Parses a catalogue; each bad entry is reported with its name.
    pub fn parse(file: &str, text: &str) -> Result<Self, CatalogueError> {
        let err =
            |entry: String, message: String| CatalogueError { file: file.into(), entry, message };
        let parsed: File = toml::from_str(text).map_err(|e| err("(file)".into(), e.to_string()))?;
        let mut props = Vec::with_capacity(parsed.prop.len());
        let mut names = BTreeSet::new();
        for (i, table) in parsed.prop.into_iter().enumerate() {
            let entry = table
                .get("name")
                .and_then(|v| v.as_str())
                .map_or(format!("#{}", i + 1), |n| format!("`{n}`"));
            let prop: Prop = table
                .try_into()
                .map_err(|e: toml::de::Error| err(entry.clone(), e.message().to_string()))?;
            if prop.parts.is_empty() {
                return Err(err(entry, "has no parts".into()));
            }
            for p in &prop.parts {
                p.shape.validate().map_err(|m| err(entry.clone(), m))?;
            }
            if !(prop.mass.is_finite() && prop.mass > 0.0) {
                return Err(err(entry, format!("mass {} must be positive", prop.mass)));
            }
            if prop.material.color.iter().any(|c| !(0.0..=1.0).contains(c)) {
                return Err(err(
                    entry,
                    format!("colour {:?} must lie in 0..1", prop.material.color),
                ));
            }
            if !names.insert(prop.name.clone()) {
                return Err(err(entry, "appears twice".into()));
            }
            props.push(prop);
        }
        Ok(Self { props })
    }

    /// The prop called `name`, or the did-you-mean error.
    pub fn get(&self, name: &str) -> Result<&Prop, UnknownName> {
        self.props.iter().find(|p| p.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.props.iter().map(|p| p.name.as_str()).collect();
            UnknownName::new("prop", name, &names)
        })
    }

    /// Every prop, in file order.
    pub fn props(&self) -> &[Prop] {
        &self.props
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_builtin_catalogue_has_every_spp_object() {
        let c = Catalogue::builtin();
        for name in [
            "red apple",
            "bread",
            "sponge",
            "blue cube",
            "green apple",
            "tomato",
            "potato",
            "mug",
            "striped plate",
            "baking pan",
            "metal bowl",
            "saucer",
            "wooden bowl",
            "bamboo box",
            "rusty pan",
            "pot",
            "fridge",
            "shelves",
            "house plant",
        ] {
            c.get(name).unwrap();
        }
        assert_eq!(c.get("baking pan").unwrap().parts.len(), 5);
        assert_eq!(c.get("red apple").unwrap().role, Role::Pickable);
    }

    #[test]
    fn unknown_props_suggest_the_closest_name() {
        let e = Catalogue::builtin().get("red aple").unwrap_err().to_string();
        assert!(e.contains("did you mean `red apple`?"), "{e}");
    }

    #[test]
    fn malformed_entries_are_errors_naming_the_entry() {
        let good = "[[prop]]\nname = \"x\"\ncategory = \"c\"\nrole = \"pickable\"\nmass = 1.0\n\
            material = { color = [0.5, 0.5, 0.5] }\nparts = [{ shape = \"sphere\", radius = 0.1 }]\n";
        assert!(Catalogue::parse("t.toml", good).is_ok());
        let cases = [
            (good.replace("pickable", "edible"), "prop `x`", "edible"),
            (good.replace("radius = 0.1", "radius = -0.1"), "prop `x`", "positive"),
            (good.replace("mass = 1.0", "mass = 0.0"), "prop `x`", "mass"),
            (good.replace("sphere", "torus"), "prop `x`", "torus"),
            (good.replace("name = \"x\"\n", ""), "prop #1", "name"),
            (format!("{good}{good}"), "prop `x`", "twice"),
        ];
        for (text, entry, word) in cases {
            let e = Catalogue::parse("t.toml", &text).unwrap_err().to_string();
            assert!(e.contains(entry) && e.contains(word), "`{e}` lacks `{entry}` or `{word}`");
        }
    }
}
