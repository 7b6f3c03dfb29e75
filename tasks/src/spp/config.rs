//! A split's configuration of SPP (the `[config]` table of `splits/spp/*.toml`), checked
//! against the prop catalogue.

use serde::{Deserialize, Serialize};
use spp_benchmark::TaskError;

use crate::sim::assets::{Catalogue, Role};

/// Where a reset places the object and the container.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Placement {
    /// Training: the container fixed at the countertop space's centre, the object drawn from
    /// the space.
    Train,
    /// Pos-OoD: the container drawn from the same countertop space as the object (rotation
    /// unchanged), so no position lies outside what training showed (the reference's
    /// `fixed_container = False`).
    Countertop,
    /// `pos-ood-wide` (semantics v2's Pos-OoD, an extra split): object and container anywhere
    /// on the reachable table, the container at a random yaw.
    Wide,
}

/// The object budgets of the paper.
pub const BUDGETS: [usize; 3] = [1, 2, 4];

/// One split's configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SppConfig {
    /// Target objects (catalogue names, role `pickable`), in budget order.
    pub objects: Vec<String>,
    /// Containers (catalogue names, role `receptacle`), in budget order.
    pub containers: Vec<String>,
    /// Whether the object budget picks the first `budget` of each list (train, pos-ood,
    /// vis-ood); when false every listed object and container is used (obj-ood, all-ood).
    pub budgeted: bool,
    /// Where resets place the object and the container.
    pub placement: Placement,
    /// Vis-OoD looks: random colours and materials of table top, legs, walls and floor, and a
    /// random light colour and intensity.
    #[serde(default)]
    pub random_looks: bool,
    /// Background furniture in the room (All-OoD), catalogue names of role `furniture`.
    #[serde(default)]
    pub distractors: Vec<String>,
}

impl SppConfig {
    /// Checks every name against the catalogue and its role, and that the lists are usable.
    pub fn validate(&self, catalogue: &Catalogue) -> Result<(), TaskError> {
        let lists = [
            ("objects", &self.objects, Role::Pickable),
            ("containers", &self.containers, Role::Receptacle),
            ("distractors", &self.distractors, Role::Furniture),
        ];
        for (what, names, role) in lists {
            if names.is_empty() && role != Role::Furniture {
                return Err(TaskError::Config(format!("the split's `{what}` list is empty")));
            }
            for name in names {
                let prop = catalogue.get(name).map_err(|e| TaskError::Config(e.to_string()))?;
                if prop.role != role {
                    return Err(TaskError::Config(format!(
                        "`{name}` in `{what}` is a {:?} prop, not {role:?}",
                        prop.role
                    )));
                }
            }
        }
        if self.budgeted && (self.objects.len() < 4 || self.containers.len() < 4) {
            return Err(TaskError::Config(format!(
                "a budgeted split lists at least 4 objects and 4 containers (budgets {BUDGETS:?}); \
                 it has {} and {}",
                self.objects.len(),
                self.containers.len()
            )));
        }
        Ok(())
    }

    /// The objects and containers a reset draws from under object budget `budget`.
    pub fn pool(&self, budget: usize) -> (&[String], &[String]) {
        if self.budgeted {
            (&self.objects[..budget], &self.containers[..budget])
        } else {
            (&self.objects, &self.containers)
        }
    }
}

/// Parses the `budget` option value, naming the accepted ones when it is bad.
pub fn parse_budget(value: Option<&String>) -> Result<usize, TaskError> {
    let Some(v) = value else { return Ok(1) };
    match v.trim().parse::<usize>() {
        Ok(b) if BUDGETS.contains(&b) => Ok(b),
        _ => Err(TaskError::Config(format!(
            "option `budget` has bad value `{v}`; accepted: 1, 2, 4 (objects and containers seen \
             in training)"
        ))),
    }
}
