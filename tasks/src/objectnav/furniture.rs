//! Furniture built from primitives: tables, shelves, counters, sofas, beds... Each piece
//! stands on z = 0 centred on its footprint with its back toward -x (against a wall), and
//! names the surfaces goal objects may stand on.

use serde::{Deserialize, Serialize};
use spp_benchmark::StreamRng;

use super::furniture_pieces::{
    armchair, bed, coffee_table, counter, fridge, nightstand, shelf, sofa, table, tv_stand,
};
pub use super::furniture_pieces::{Piece, Surface};

/// A kind of furniture.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FurnitureKind {
    /// A low table in the middle of a living room.
    CoffeeTable,
    /// A dining or work table.
    Table,
    /// A low bookcase with two inner boards and a top.
    Shelf,
    /// A kitchen counter.
    Counter,
    /// A low cabinet for the television.
    TvStand,
    /// A bedside table.
    Nightstand,
    /// A sofa.
    Sofa,
    /// A bed.
    Bed,
    /// A fridge.
    Fridge,
    /// An armchair.
    Armchair,
}

impl FurnitureKind {
    /// Builds a piece with a size and look drawn from `rng`.
    pub fn build(self, rng: &mut StreamRng) -> Piece {
        match self {
            FurnitureKind::CoffeeTable => coffee_table(rng),
            FurnitureKind::Table => table(rng),
            FurnitureKind::Nightstand => nightstand(rng),
            FurnitureKind::TvStand => tv_stand(rng),
            FurnitureKind::Counter => counter(rng),
            FurnitureKind::Shelf => shelf(rng),
            FurnitureKind::Sofa => sofa(rng),
            FurnitureKind::Armchair => armchair(rng),
            FurnitureKind::Bed => bed(rng),
            FurnitureKind::Fridge => fridge(rng),
        }
    }
}
