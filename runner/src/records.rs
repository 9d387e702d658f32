//! Engine values in their wire form.

use sph_engine::Diagnostics;
use sph_proto::DiagnosticsRecord;

/// The wire record of one step's diagnostics.
pub fn diagnostics_record(d: &Diagnostics) -> DiagnosticsRecord {
    DiagnosticsRecord {
        step: d.step,
        t: d.t,
        dt: d.dt,
        kinetic_energy: d.kinetic_energy,
        internal_energy: d.internal_energy,
        potential_energy: d.potential_energy,
        total_energy: d.total_energy,
        momentum: d.momentum.into(),
        angular_momentum: d.angular_momentum.into(),
        mass: d.mass,
        mean_neighbours: d.mean_neighbours,
        max_neighbours: d.max_neighbours,
    }
}
