//! Weakly compressible liquids (issue #4): the tait equation of state, wall blocks, hydrostatic
//! initialisation, physical viscosity, wall slip, the liquid SPH options, the derived sound
//! speed and its warning, and the liquid reference solutions.

mod common;

use common::{errors, malformed, refused, sod_1d, sod_2d};
use serde_json::{json, Value};
use sph_proto::{
    parse_case, parse_case_spec, validate_case, BlockKindSpec, BoundarySpec, Case, CaseSpec,
    ConductivitySpec, CouetteSpec, DamBreakSpec, DensitySpec, EosSpec, FieldError, HydrostaticSpec,
    LidDrivenCavitySpec, Limits, PhysicalViscositySpec, PoiseuilleSpec, PrecisionSpec,
    PressureSpec, Reference, ShiftingSpec, TaylorGreenSpec, Thermo, WallSlipSpec,
};

const G: f64 = 9.81;

/// A small 2-D tank: the unit box with nothing at its faces, walls three spacings thick on the
/// bottom and the sides (wall blocks), and water 0.5 deep at rest, hydrostatic.
fn tank() -> Value {
    let wall = |min: [f64; 2], max: [f64; 2]| {
        json!({ "kind": "wall", "box": { "min": min, "max": max },
                "spacing": 0.02, "density": 1000.0 })
    };
    json!({
        "name": "tank",
        "dimension": 2,
        "domain": { "min": [0.0, 0.0], "max": [1.0, 1.0], "boundaries": ["none", "none"] },
        "particles": [
            { "box": { "min": [0.06, 0.06], "max": [0.94, 0.56] }, "spacing": 0.02,
              "density": 1000.0, "hydrostatic": true },
            wall([0.0, 0.0], [1.0, 0.06]),
            wall([0.0, 0.06], [0.06, 1.0]),
            wall([0.94, 0.06], [1.0, 1.0])
        ],
        "physics": {
            "eos": { "tait": { "rho0": 1000.0 } },
            "viscosity": { "monaghan1992": { "alpha": 0.1, "beta": 0.0 } },
            "gravity": [0.0, -G]
        },
        "sph": { "kernel": "wendland_c2", "smoothing_length": "fixed",
                 "density": "continuity", "delta_sph": 0.1 },
        "time": { "end": 2.0 }
    })
}

fn valid(case: &Value) -> Case {
    parse_case(&case.to_string(), &Limits::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

#[test]
fn the_tank_parses_with_its_defaults_resolved() {
    let case = valid(&tank());
    assert_eq!(case.domain.boundaries, vec![BoundarySpec::None; 2]);
    let kinds: Vec<BlockKindSpec> = case.blocks.iter().map(|b| b.kind).collect();
    assert_eq!(
        kinds,
        [
            BlockKindSpec::Fluid,
            BlockKindSpec::Wall,
            BlockKindSpec::Wall,
            BlockKindSpec::Wall
        ]
    );
    assert!(case.blocks[0].hydrostatic);
    assert!(!case.blocks[1].hydrostatic);
    assert!(case.blocks.iter().all(|b| b.initial == Thermo::FromDensity));
    assert_eq!(case.blocks[0].counts, vec![44, 25]);
    assert_eq!(case.fluid_particle_count(), 44 * 25);
    assert_eq!(case.wall_particle_count(), 50 * 3 + 2 * 3 * 47);
    assert_eq!(
        case.particle_count(),
        case.fluid_particle_count() + case.wall_particle_count()
    );
    assert_eq!(
        case.physics.eos,
        EosSpec::Tait {
            rho0: 1000.0,
            c0: None,
            gamma: 7.0,
            background_pressure: 0.0
        }
    );
    // No energy equation: no conductivity by default.
    assert_eq!(case.physics.conductivity, ConductivitySpec::None);
    assert_eq!(case.physics.physical_viscosity, PhysicalViscositySpec::None);
    assert_eq!(case.physics.wall.slip, WallSlipSpec::NoSlip);
    assert_eq!(case.physics.expected_max_speed, None);
    assert_eq!(case.sph.density, DensitySpec::Continuity);
    assert_eq!(case.sph.delta_sph, Some(0.1));
    assert_eq!(case.sph.shepard_every, None);
    assert_eq!(case.sph.xsph, None);
    assert_eq!(case.sph.shifting, ShiftingSpec::None);
    assert!(case.warnings().is_empty(), "{:?}", case.warnings());
}

#[test]
fn the_tank_sound_speed_is_ten_times_the_free_fall_speed() {
    let case = valid(&tank());
    // The water's top (0.56) above the lowest point of any block (the bottom wall, 0).
    let h = 0.56;
    assert!(close(case.expected_max_speed(), (2.0 * G * h).sqrt()));
    assert!(close(
        case.sound_speed().unwrap(),
        10.0 * (2.0 * G * h).sqrt()
    ));
    // A given c0 is returned as is.
    let mut c = tank();
    c["physics"]["eos"]["tait"]["c0"] = json!(50.0);
    assert_eq!(valid(&c).sound_speed(), Some(50.0));
    // The ideal gas has no tait sound speed.
    assert_eq!(valid(&sod_1d()).sound_speed(), None);
}

#[test]
fn solid_faces_hold_the_fluid_at_the_domain_floor() {
    // No wall blocks: the "solid" bottom face is the floor, 1 below the water's top.
    let mut c = tank();
    c["domain"]["max"] = json!([1.0, 2.0]);
    c["domain"]["boundaries"] = json!(["solid", "solid"]);
    c["particles"] = json!([{ "box": { "min": [0.0, 1.0], "max": [1.0, 1.5] },
                             "spacing": 0.05, "density": 1000.0 }]);
    let case = valid(&c);
    assert_eq!(case.domain.boundaries, vec![BoundarySpec::Solid; 2]);
    assert!(close(case.expected_max_speed(), (2.0 * G * 1.5).sqrt()));
    // With "none" faces the fluid block itself is the lowest point: H = its height.
    c["domain"]["boundaries"] = json!(["none", "none"]);
    assert!(close(
        valid(&c).expected_max_speed(),
        (2.0 * G * 0.5).sqrt()
    ));
}

#[test]
fn block_velocities_and_the_hint_raise_the_expected_speed() {
    let mut c = tank();
    // A moving lid, faster than the free fall (3.31 m/s).
    c["particles"][1]["velocity"] = json!([1.2, 1.6]);
    assert!(close(
        valid(&c).expected_max_speed(),
        (2.0 * G * 0.56).sqrt()
    ));
    c["particles"][1]["velocity"] = json!([6.0, 8.0]);
    assert!(close(valid(&c).expected_max_speed(), 10.0));
    c["physics"]["expected_max_speed"] = json!(12.5);
    let case = valid(&c);
    assert_eq!(case.physics.expected_max_speed, Some(12.5));
    assert!(close(case.sound_speed().unwrap(), 125.0));
    // Without gravity, a lattice at rest has nothing to derive c0 from unless hinted.
    let mut c = tank();
    c["physics"].as_object_mut().unwrap().remove("gravity");
    c["particles"][0]["hydrostatic"] = json!(false);
    refused(c.clone(), "/physics/eos/tait", "give c0");
    c["physics"]["expected_max_speed"] = json!(1.0);
    assert_eq!(valid(&c).sound_speed(), Some(10.0));
}

#[test]
fn a_small_c0_is_a_warning_not_an_error() {
    let mut c = tank();
    // Water 0.2 high above the floor: sqrt(2 g 0.2) = 1.98 m/s.
    c["particles"][0]["box"]["max"] = json!([0.94, 0.2]);
    c["physics"]["eos"]["tait"]["c0"] = json!(5.0);
    let case = valid(&c);
    assert_eq!(
        case.warnings(),
        vec![FieldError::new(
            "/physics/eos/tait/c0",
            "c0 = 5 is less than 10 × the expected maximum speed 1.98 (= 19.8): \
             density errors above 1 %"
        )]
    );
    c["physics"]["eos"]["tait"]["c0"] = json!(19.9);
    assert!(valid(&c).warnings().is_empty());
    // Gases never warn.
    assert!(valid(&sod_2d()).warnings().is_empty());
}

#[test]
fn tait_blocks_give_density_only() {
    let mut c = tank();
    c["particles"][0]["pressure"] = json!(1.0e5);
    refused(
        c,
        "/particles/0/pressure",
        "not used with the tait equation of state: the pressure follows from the density",
    );
    let mut c = tank();
    c["particles"][0]["internal_energy"] = json!(1.0);
    refused(
        c,
        "/particles/0/internal_energy",
        "not used with the tait equation of state",
    );
}

#[test]
fn wall_blocks_take_no_pressure_with_any_eos() {
    let mut c = tank();
    c["particles"][1]["pressure"] = json!(1.0e5);
    refused(c, "/particles/1/pressure", "not used with wall blocks");
    // An ideal gas in a box of wall blocks: the fluid needs its pressure, the walls not.
    let mut c = sod_1d();
    c["particles"][1]["kind"] = json!("wall");
    c["particles"][1]
        .as_object_mut()
        .unwrap()
        .remove("pressure");
    let case = valid(&c);
    assert_eq!(case.blocks[1].kind, BlockKindSpec::Wall);
    assert_eq!(case.blocks[1].initial, Thermo::FromDensity);
    assert_eq!(case.blocks[0].initial, Thermo::Pressure(1.0));
    // Ideal gas fluid blocks still need exactly one.
    let mut c = sod_1d();
    c["particles"][0]
        .as_object_mut()
        .unwrap()
        .remove("pressure");
    refused(c, "/particles/0", "got neither");
}

#[test]
fn at_least_one_fluid_block() {
    let mut c = tank();
    c["particles"][0]["kind"] = json!("wall");
    c["particles"][0]["hydrostatic"] = json!(false);
    refused(c, "/particles", "must have at least 1 fluid block");
}

#[test]
fn hydrostatic_needs_gravity_and_the_tait_eos() {
    let mut c = tank();
    c["physics"].as_object_mut().unwrap().remove("gravity");
    c["physics"]["eos"]["tait"]["c0"] = json!(30.0);
    refused(c, "/particles/0/hydrostatic", "needs physics.gravity");
    let mut c = tank();
    c["physics"]["gravity"] = json!([0.0, 0.0]);
    c["physics"]["eos"]["tait"]["c0"] = json!(30.0);
    refused(
        c,
        "/particles/0/hydrostatic",
        "needs a non-zero physics.gravity",
    );
    let mut c = sod_2d();
    c["particles"][0]["hydrostatic"] = json!(true);
    c["physics"]["gravity"] = json!([0.0, -1.0]);
    refused(
        c,
        "/particles/0/hydrostatic",
        "needs the tait equation of state",
    );
    let mut c = tank();
    c["particles"][1]["hydrostatic"] = json!(true);
    refused(
        c,
        "/particles/1/hydrostatic",
        "only fluid blocks can be hydrostatic",
    );
    let mut c = tank();
    c["particles"][0]["density"] = json!(998.0);
    refused(
        c,
        "/particles/0/density",
        "must be rho0 (1000) for a hydrostatic block, got 998",
    );
}

#[test]
fn tait_parameters() {
    let mut c = tank();
    c["physics"]["eos"]["tait"]["c0"] = json!(0.0);
    refused(c, "/physics/eos/tait/c0", "must be > 0, got 0");
    let mut c = tank();
    c["physics"]["eos"]["tait"]["c0"] = json!(-30.0);
    refused(c, "/physics/eos/tait/c0", "must be > 0, got -30");
    let mut c = tank();
    c["physics"]["eos"]["tait"]["rho0"] = json!(-1.0);
    refused(c, "/physics/eos/tait/rho0", "must be > 0, got -1");
    let mut c = tank();
    c["physics"]["eos"]["tait"]["gamma"] = json!(1.0);
    refused(c, "/physics/eos/tait/gamma", "must be > 1, got 1");
    let mut c = tank();
    c["physics"]["eos"]["tait"]["background_pressure"] = json!(-1.0);
    refused(
        c,
        "/physics/eos/tait/background_pressure",
        "must be ≥ 0, got -1",
    );
    let mut c = tank();
    c["physics"]["eos"]["tait"]
        .as_object_mut()
        .unwrap()
        .remove("rho0");
    malformed(
        &c.to_string(),
        "/physics/eos/tait/rho0",
        "missing field `rho0`",
    );
}

#[test]
fn conductivity_is_refused_with_the_tait_eos() {
    let mut c = tank();
    c["physics"]["conductivity"] = json!({ "price2008": {} });
    refused(
        c,
        "/physics/conductivity",
        "not used with the tait equation of state",
    );
    let mut c = tank();
    c["physics"]["conductivity"] = json!("none");
    assert_eq!(valid(&c).physics.conductivity, ConductivitySpec::None);
}

#[test]
fn physical_viscosity_and_wall_slip() {
    let mut c = tank();
    c["physics"]["physical_viscosity"] = json!({ "morris1997": { "nu": 1.0e-6 } });
    c["physics"]["wall"] = json!({ "slip": "free_slip" });
    let case = valid(&c);
    assert_eq!(
        case.physics.physical_viscosity,
        PhysicalViscositySpec::Morris1997 { nu: 1.0e-6 }
    );
    assert_eq!(case.physics.wall.slip, WallSlipSpec::FreeSlip);
    let mut c = tank();
    c["physics"]["physical_viscosity"] = json!({ "morris1997": { "nu": -1.0e-6 } });
    refused(
        c,
        "/physics/physical_viscosity/morris1997/nu",
        "must be > 0, got -0.000001",
    );
    let mut c = tank();
    c["physics"]["wall"] = json!({ "slip": "sticky" });
    malformed(
        &c.to_string(),
        "/physics/wall/slip",
        "unknown variant `sticky`, expected `no_slip` or `free_slip`",
    );
    let mut c = tank();
    c["physics"]["expected_max_speed"] = json!(0.0);
    refused(c, "/physics/expected_max_speed", "must be > 0, got 0");
}

#[test]
fn mixed_precision_is_the_plain_pair_loops() {
    let mut c = tank();
    c["sph"]["precision"] = json!("mixed");
    c["sph"]["smoothing_length"] = json!("fixed");
    assert_eq!(valid(&c).sph.precision, PrecisionSpec::Mixed);
    assert_eq!(valid(&tank()).sph.precision, PrecisionSpec::F64);
    c["sph"]["smoothing_length"] = json!("adaptive");
    refused(c, "/sph/precision", "smoothing_length \"adaptive\"");
    let mut c = tank();
    c["sph"]["precision"] = json!("mixed");
    c["sph"]["smoothing_length"] = json!("fixed");
    c["sph"]["xsph"] = json!(0.5);
    refused(c, "/sph/precision", "which xsph does not take");
    let mut c = tank();
    c["sph"]["precision"] = json!("f16");
    malformed(&c.to_string(), "/sph/precision", "unknown variant `f16`");
}

#[test]
fn continuity_options() {
    let mut c = tank();
    c["sph"]["density"] = json!("summation");
    refused(c, "/sph/delta_sph", "only used with density \"continuity\"");
    let mut c = tank();
    c["sph"]["delta_sph"] = json!(1.5);
    refused(c, "/sph/delta_sph", "must be in [0, 1], got 1.5");
    // δ-SPH's diffusion scales with the tait c0: a gas has none to give (the rule lives here,
    // at its pointer, and the engine's scene takes δ-SPH with its c0 already built in).
    let mut c = sod_1d();
    c["sph"]["density"] = json!("continuity");
    c["sph"]["delta_sph"] = json!(0.1);
    refused(c, "/sph/delta_sph", "it needs the tait equation of state");
    let mut c = tank();
    c["sph"]["shepard_every"] = json!(0);
    refused(c, "/sph/shepard_every", "must be ≥ 1, got 0");
    let mut c = tank();
    c["sph"]["shepard_every"] = json!(30);
    assert_eq!(valid(&c).sph.shepard_every, Some(30));
    c["sph"]["density"] = json!("summation");
    c["sph"].as_object_mut().unwrap().remove("delta_sph");
    refused(
        c,
        "/sph/shepard_every",
        "only used with density \"continuity\"",
    );
    let mut c = tank();
    c["sph"]["xsph"] = json!(0.5);
    assert_eq!(valid(&c).sph.xsph, Some(0.5));
    c["sph"]["xsph"] = json!(-0.5);
    refused(c, "/sph/xsph", "must be in [0, 1], got -0.5");
}

#[test]
fn shifting() {
    let mut c = tank();
    // Only the schemes the engine runs are offered.
    c["sph"]["shifting"] = json!("lind2012");
    malformed(
        &c.to_string(),
        "/sph/shifting",
        "unknown variant `lind2012`",
    );
    c["sph"]["shifting"] = json!("transport_velocity");
    refused(
        c.clone(),
        "/sph/shifting",
        "transport_velocity needs background_pressure > 0",
    );
    c["physics"]["eos"]["tait"]["background_pressure"] = json!(1.0e4);
    assert_eq!(valid(&c).sph.shifting, ShiftingSpec::TransportVelocity);
    let mut c = sod_1d();
    c["sph"]["shifting"] = json!("transport_velocity");
    refused(
        c,
        "/sph/shifting",
        "transport_velocity needs the tait equation of state",
    );
}

#[test]
fn edac_pressure() {
    let mut c = tank();
    assert_eq!(valid(&c).sph.pressure, PressureSpec::EquationOfState);
    c["sph"]["pressure"] = json!({ "edac": {} });
    assert_eq!(valid(&c).sph.pressure, PressureSpec::Edac { alpha: 0.5 });
    c["sph"]["pressure"] = json!({ "edac": { "alpha": 0.0 } });
    refused(
        c.clone(),
        "/sph/pressure/edac/alpha",
        "must be in (0, 10], got 0",
    );
    c["sph"]["pressure"] = json!("edac_tvf");
    malformed(
        &c.to_string(),
        "/sph/pressure",
        "unknown variant `edac_tvf`",
    );
    let mut c = sod_1d();
    c["sph"]["pressure"] = json!({ "edac": { "alpha": 0.5 } });
    refused(c, "/sph/pressure", "it needs the tait equation of state");
}

#[test]
fn wall_blocks_must_lie_inside_the_domain() {
    let mut c = tank();
    c["particles"][1]["box"]["min"] = json!([0.0, -0.06]);
    c["particles"][1]["box"]["max"] = json!([1.0, 0.0]);
    refused(
        c,
        "/particles/1/box",
        "box [-0.06, 0] along axis 1 is outside the domain [0, 1]",
    );
}

#[test]
fn liquid_references_validate_their_shape() {
    let with = |reference: Value| {
        let mut c = tank();
        c["reference"] = reference;
        c
    };
    let ok = [
        (
            json!({ "hydrostatic": { "surface": 0.56, "axis": 1 } }),
            Reference::Hydrostatic(HydrostaticSpec {
                surface: 0.56,
                axis: 1,
            }),
        ),
        (
            json!({ "dam_break": { "column_width": 1.0, "column_height": 2.0 } }),
            Reference::DamBreak(DamBreakSpec {
                column_width: 1.0,
                column_height: 2.0,
            }),
        ),
        (
            json!({ "poiseuille": { "body_force": 1e-4, "width": 1e-3, "axis": 1 } }),
            Reference::Poiseuille(PoiseuilleSpec {
                body_force: 1e-4,
                width: 1e-3,
                axis: 1,
            }),
        ),
        (
            json!({ "couette": { "wall_velocity": 1.25e-5, "width": 1e-3, "axis": 1 } }),
            Reference::Couette(CouetteSpec {
                wall_velocity: 1.25e-5,
                width: 1e-3,
                axis: 1,
            }),
        ),
        (
            json!({ "taylor_green": { "u0": 1.0, "reynolds": 100.0 } }),
            Reference::TaylorGreen(TaylorGreenSpec {
                u0: 1.0,
                reynolds: 100.0,
            }),
        ),
        (
            json!({ "lid_driven_cavity": { "reynolds": 100.0, "lid_velocity": 1.0 } }),
            Reference::LidDrivenCavity(LidDrivenCavitySpec {
                reynolds: 100.0,
                lid_velocity: 1.0,
            }),
        ),
    ];
    for (json, expected) in ok {
        assert_eq!(valid(&with(json)).reference, Some(expected));
    }
    let bad = [
        (
            json!({ "hydrostatic": { "surface": 1.5, "axis": 1 } }),
            "/reference/hydrostatic/surface",
            "must lie inside the domain along axis 1 [0, 1], got 1.5",
        ),
        (
            json!({ "hydrostatic": { "surface": 0.5, "axis": 2 } }),
            "/reference/hydrostatic/axis",
            "must be < dimension (2), got 2",
        ),
        (
            json!({ "dam_break": { "column_width": 0.0, "column_height": 2.0 } }),
            "/reference/dam_break/column_width",
            "must be > 0, got 0",
        ),
        (
            json!({ "poiseuille": { "body_force": 0.0, "width": 1e-3, "axis": 1 } }),
            "/reference/poiseuille/body_force",
            "must not be 0",
        ),
        (
            json!({ "couette": { "wall_velocity": 1.0, "width": -1.0, "axis": 1 } }),
            "/reference/couette/width",
            "must be > 0, got -1",
        ),
        (
            json!({ "taylor_green": { "u0": 1.0, "reynolds": 0.0 } }),
            "/reference/taylor_green/reynolds",
            "must be > 0, got 0",
        ),
        (
            json!({ "lid_driven_cavity": { "reynolds": 100.0, "lid_velocity": 0.0 } }),
            "/reference/lid_driven_cavity/lid_velocity",
            "must not be 0",
        ),
    ];
    for (json, pointer, phrase) in bad {
        refused(with(json), pointer, phrase);
    }
    // The 2-D benchmarks refuse other dimensions.
    let mut c = sod_1d();
    c["reference"] = json!({ "lid_driven_cavity": { "reynolds": 100.0, "lid_velocity": 1.0 } });
    refused(
        c,
        "/reference/lid_driven_cavity",
        "the lid-driven cavity reference needs dimension 2, the case has dimension 1",
    );
    let mut c = sod_1d();
    c["reference"] = json!({ "couette": { "wall_velocity": 1.0, "width": 1.0, "axis": 0 } });
    refused(c, "/reference/couette", "needs dimension 2 to 3");
    // A reference's unknown key is a shape error.
    let c = with(json!({ "taylor_green": { "u0": 1.0, "reynolds": 100.0, "nu": 0.01 } }));
    malformed(
        &c.to_string(),
        "/reference/taylor_green/nu",
        "unknown field `nu`",
    );
}

#[test]
fn the_tank_round_trips_through_json() {
    let mut c = tank();
    c["physics"]["physical_viscosity"] = json!({ "morris1997": { "nu": 1.0e-6 } });
    c["sph"]["shifting"] = json!("transport_velocity");
    c["physics"]["eos"]["tait"]["background_pressure"] = json!(1.0e3);
    c["reference"] = json!({ "hydrostatic": { "surface": 0.56, "axis": 1 } });
    let spec = parse_case_spec(&c.to_string()).unwrap();
    let again: CaseSpec =
        serde_json::from_str(&serde_json::to_string_pretty(&spec).unwrap()).unwrap();
    assert_eq!(spec, again);
    let limits = Limits::default();
    assert_eq!(
        validate_case(&spec, &limits).unwrap(),
        validate_case(&again, &limits).unwrap()
    );
}

#[test]
fn every_liquid_problem_is_reported_at_once() {
    let mut c = tank();
    c["particles"][0]["pressure"] = json!(1.0);
    c["physics"]["eos"]["tait"]["c0"] = json!(-1.0);
    c["physics"]["physical_viscosity"] = json!({ "morris1997": { "nu": 0.0 } });
    c["sph"]["density"] = json!("summation");
    let pointers: Vec<String> = errors(&c).into_iter().map(|e| e.pointer).collect();
    assert_eq!(
        pointers,
        [
            "/particles/0/pressure",
            "/physics/eos/tait/c0",
            "/physics/physical_viscosity/morris1997/nu",
            "/sph/delta_sph",
        ]
    );
}

#[test]
fn a_bad_viscosity_does_not_hide_the_physics_after_it() {
    let mut c = tank();
    c["physics"]["eos"]["tait"]["rho0"] = json!(0.0);
    c["physics"]["viscosity"]["monaghan1992"]["alpha"] = json!(-1.0);
    c["physics"]["physical_viscosity"] = json!({ "morris1997": { "nu": 0.0 } });
    c["physics"]["gravity"] = json!([-9.81]);
    let pointers: Vec<String> = errors(&c).into_iter().map(|e| e.pointer).collect();
    assert_eq!(
        pointers,
        [
            "/physics/eos/tait/rho0",
            "/physics/viscosity/monaghan1992/alpha",
            "/physics/physical_viscosity/morris1997/nu",
            "/physics/gravity",
        ]
    );
}

#[test]
fn the_schema_documents_the_liquid_defaults() {
    let schema = sph_proto::case_schema();
    let d = &schema["definitions"];
    let tait = d["EosSpec"]["oneOf"]
        .as_array()
        .unwrap()
        .iter()
        .find_map(|v| v["properties"].get("tait"))
        .expect("a tait variant");
    assert_eq!(tait["properties"]["gamma"]["default"], 7.0);
    assert_eq!(tait["properties"]["background_pressure"]["default"], 0.0);
    assert_eq!(tait["required"], json!(["rho0"]));
    let block = &d["BlockSpec"]["properties"];
    assert_eq!(block["kind"]["default"], "fluid");
    assert_eq!(block["hydrostatic"]["default"], false);
    assert_eq!(d["SphSpec"]["properties"]["shifting"]["default"], "none");
    assert_eq!(
        d["PhysicsSpec"]["properties"]["wall"]["default"],
        json!({ "slip": "no_slip" })
    );
    assert_eq!(
        d["PhysicsSpec"]["properties"]["physical_viscosity"]["default"],
        "none"
    );
}

/// The Taylor–Green vortex in the periodic unit box, as the preset sets it up.
fn vortex() -> Value {
    json!({
        "name": "vortex",
        "dimension": 2,
        "domain": { "min": [0.0, 0.0], "max": [1.0, 1.0],
                    "boundaries": ["periodic", "periodic"] },
        "particles": [
            { "box": { "min": [0.0, 0.0], "max": [1.0, 1.0] }, "spacing": 0.05,
              "density": 1.0, "velocity_field": { "taylor_green": { "amplitude": 1.0 } } }
        ],
        "physics": {
            "eos": { "tait": { "rho0": 1.0, "background_pressure": 100.0 } },
            "viscosity": "none",
            "physical_viscosity": { "morris1997": { "nu": 0.01 } }
        },
        "sph": { "shifting": "transport_velocity", "smoothing_length": "fixed" },
        "time": { "end": 0.1 },
        "reference": { "taylor_green": { "u0": 1.0, "reynolds": 100.0 } }
    })
}

#[test]
fn a_taylor_green_block_sets_the_expected_speed_and_the_sound_speed() {
    let case = valid(&vortex());
    assert_eq!(
        case.blocks[0].velocity_field,
        Some(sph_proto::VelocityFieldSpec::TaylorGreen { amplitude: 1.0 })
    );
    assert_eq!(case.sph.shifting, ShiftingSpec::TransportVelocity);
    // c0 derived from the field's amplitude: 10 × U.
    assert!(close(case.expected_max_speed(), 1.0));
    assert!(close(case.sound_speed().unwrap(), 10.0));
}

#[test]
fn a_velocity_field_is_refused_where_it_cannot_apply() {
    let mut c = vortex();
    c["particles"][0]["velocity"] = json!([1.0, 0.0]);
    refused(c, "/particles/0/velocity_field", "not both");

    let mut c = vortex();
    c["particles"][0]["velocity_field"]["taylor_green"]["amplitude"] = json!(0.0);
    refused(
        c,
        "/particles/0/velocity_field/taylor_green/amplitude",
        "> 0",
    );

    let mut c = vortex();
    c["domain"]["max"] = json!([2.0, 1.0]);
    c["particles"][0]["box"]["max"] = json!([2.0, 1.0]);
    refused(c, "/particles/0/box", "square");

    let mut c = vortex();
    c["particles"].as_array_mut().unwrap().push(json!({
        "kind": "wall", "box": { "min": [0.0, 0.0], "max": [0.1, 0.1] }, "spacing": 0.05,
        "density": 1.0, "velocity_field": { "taylor_green": { "amplitude": 1.0 } }
    }));
    c["particles"][0]["box"]["min"] = json!([0.1, 0.0]);
    let errors = errors(&c);
    assert!(
        errors
            .iter()
            .any(|e| e.pointer == "/particles/1/velocity_field" && e.detail.contains("fluid")),
        "{errors:#?}"
    );
}

#[test]
fn a_block_may_be_jittered_by_up_to_half_a_spacing() {
    let mut c = vortex();
    assert_eq!(valid(&c).blocks[0].jitter, None);
    c["particles"][0]["jitter"] = json!(0.1);
    assert_eq!(valid(&c).blocks[0].jitter, Some(0.1));
    c["particles"][0]["jitter"] = json!(0.7);
    refused(c, "/particles/0/jitter", "must be in [0, 0.5], got 0.7");
}
