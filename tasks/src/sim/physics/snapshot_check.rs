//! Whether a decoded physics state fits the world it is restored into: the same bodies and
//! colliders, built the same way, joints between existing bodies, finite motion. Its digest has already
//! matched, so this catches a snapshot of another world (another layout or task version), not
//! tampering: rapier's own broad- and narrow-phase internals are trusted once the digest and
//! these checks pass.

use rapier3d::prelude::*;
use serde::Serialize;

use super::{PhysicsState, SnapshotError};

fn encoded<T: Serialize + ?Sized>(value: &T) -> Vec<u8> {
    bincode::serde::encode_to_vec(value, bincode::config::standard()).unwrap_or_default()
}

fn differs(what: &str) -> SnapshotError {
    SnapshotError(format!(
        "its {what} differ from this world's: a snapshot of another scene (layout, task or \
         version)"
    ))
}

/// `Ok` when `new` can replace `current`.
pub(super) fn compatible(current: &PhysicsState, new: &PhysicsState) -> Result<(), SnapshotError> {
    // Kinds change in play (a grasped object turns kinematic), handles and tags do not.
    let bodies = |s: &PhysicsState| -> Vec<(RigidBodyHandle, u128)> {
        s.bodies.iter().map(|(h, b)| (h, b.user_data)).collect()
    };
    if bodies(current) != bodies(new) {
        return Err(differs("bodies"));
    }
    for (h, b) in new.bodies.iter() {
        if !(b.position().is_finite() && b.linvel().is_finite() && b.angvel().is_finite()) {
            return Err(SnapshotError(format!("body {h:?} has a non-finite pose or velocity")));
        }
    }
    let colliders = |s: &PhysicsState| -> Vec<(ColliderHandle, Option<RigidBodyHandle>, Vec<u8>)> {
        s.colliders.iter().map(|(h, c)| (h, c.parent(), encoded(c.shared_shape()))).collect()
    };
    if colliders(current) != colliders(new) {
        return Err(differs("colliders"));
    }
    // Joints come and go in play (a grasp's drive); each must join bodies that exist.
    for (h, j) in new.impulse_joints.iter() {
        if new.bodies.get(j.body1()).is_none() || new.bodies.get(j.body2()).is_none() {
            return Err(SnapshotError(format!("joint {h:?} names a body that does not exist")));
        }
    }
    if new.multibody_joints.iter().count() != current.multibody_joints.iter().count() {
        return Err(differs("multibody joints"));
    }
    if encoded(&new.params) != encoded(&current.params) || new.gravity != current.gravity {
        return Err(differs("integration parameters"));
    }
    for pair in new.narrow_phase.contact_pairs() {
        if new.colliders.get(pair.collider1).is_none()
            || new.colliders.get(pair.collider2).is_none()
        {
            return Err(SnapshotError("a contact names a collider that does not exist".into()));
        }
    }
    Ok(())
}
