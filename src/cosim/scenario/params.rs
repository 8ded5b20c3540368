//! The FMU parameters a scenario sets, by variable name, each tied to the field of the typed
//! [`Scenario`] it is: read by [`super::validate`] (a `[plant]` / `[controller]` entry sets the field)
//! and by [`super::wiring`] (every field is set on its FMU). The names are the FMUs' (design.md §3).

use crate::model::controller::ControllerKind;
use crate::model::reaching_law::ReachingLaw;
use crate::model::scenario::Scenario;

type Get = Box<dyn Fn(&Scenario) -> Option<f64>>;
type Set = Box<dyn Fn(&mut Scenario, f64)>;

/// One FMU parameter: its name and the scenario field behind it. `get` is `None` where the field
/// holds something the FMU cannot express (e.g. a reaching law other than the DHRL).
pub struct Param {
    pub name: String,
    pub get: Get,
    pub set: Set,
}

fn param(name: impl Into<String>, get: Get, set: Set) -> Param {
    Param {
        name: name.into(),
        get,
        set,
    }
}

/// One parameter per axis: `<stem><suffix i>` for i = 0, 1, 2.
fn per_axis(
    out: &mut Vec<Param>,
    names: [&str; 3],
    get: fn(&Scenario, usize) -> Option<f64>,
    set: fn(&mut Scenario, usize, f64),
) {
    for (i, name) in names.into_iter().enumerate() {
        out.push(param(
            name,
            Box::new(move |s| get(s, i)),
            Box::new(move |s, v| set(s, i, v)),
        ));
    }
}

const AXIS_1_2_3: [&str; 3] = ["_1", "_2", "_3"];

fn numbered(stem: &str) -> [String; 3] {
    AXIS_1_2_3.map(|n| format!("{stem}{n}"))
}

/// `QuadrotorAttitude`: true inertia, largest substep and the initial state.
pub fn plant() -> Vec<Param> {
    let mut out = Vec::new();
    // (row, column) of I_xx, I_yy, I_zz, I_xy, I_xz, I_yz.
    for (name, (r, c)) in [
        ("I_xx", (0, 0)),
        ("I_yy", (1, 1)),
        ("I_zz", (2, 2)),
        ("I_xy", (0, 1)),
        ("I_xz", (0, 2)),
        ("I_yz", (1, 2)),
    ] {
        out.push(param(
            name,
            Box::new(move |s| Some(s.plant_inertia[(r, c)])),
            Box::new(move |s, v| {
                s.plant_inertia[(r, c)] = v;
                s.plant_inertia[(c, r)] = v;
            }),
        ));
    }
    out.push(param(
        "h_max",
        Box::new(|s| Some(s.plant_max_substep)),
        Box::new(|s, v| s.plant_max_substep = v),
    ));
    per_axis(
        &mut out,
        INITIAL[..3].try_into().expect("3"),
        |s, i| Some(s.initial.attitude[i]),
        |s, i, v| s.initial.attitude[i] = v,
    );
    per_axis(
        &mut out,
        INITIAL[3..].try_into().expect("3"),
        |s, i| Some(s.initial.omega[i]),
        |s, i, v| s.initial.omega[i] = v,
    );
    out
}

/// The plant parameters of the initial state, which a scenario sets in `[initial]`.
pub const INITIAL: [&str; 6] = ["phi_0", "theta_0", "psi_0", "p_0", "q_0", "r_0"];

/// The DHRL parameters (a, b, k₁, k₂) of axis `i`, eq. (13).
fn dhrl(s: &Scenario, i: usize) -> Option<[f64; 4]> {
    match s.controller.reaching[i] {
        ReachingLaw::Dhrl { a, b, k1, k2 } => Some([a, b, k1, k2]),
        _ => None,
    }
}

fn set_dhrl(s: &mut Scenario, i: usize, j: usize, v: f64) {
    let mut p = dhrl(s, i).unwrap_or_default();
    p[j] = v;
    let [a, b, k1, k2] = p;
    s.controller.reaching[i] = ReachingLaw::Dhrl { a, b, k1, k2 };
}

/// `a` and `b` are shared by the three axes in the FMU: defined only when every axis has the same.
fn shared(s: &Scenario, j: usize) -> Option<f64> {
    let v = dhrl(s, 0)?[j];
    (0..3).all(|i| dhrl(s, i).map(|p| p[j]) == Some(v)).then_some(v)
}

/// `UsdeSmcController`: Table 1, I*, the gain-unit convention and which scheme runs.
pub fn controller() -> Vec<Param> {
    let mut out = Vec::new();
    for (name, j) in [("a", 0), ("b", 1)] {
        out.push(param(
            name,
            Box::new(move |s| shared(s, j)),
            Box::new(move |s, v| (0..3).for_each(|i| set_dhrl(s, i, j, v))),
        ));
    }
    per_axis(
        &mut out,
        numbered("k1").each_ref().map(String::as_str),
        |s, i| dhrl(s, i).map(|p| p[2]),
        |s, i, v| set_dhrl(s, i, 2, v),
    );
    per_axis(
        &mut out,
        numbered("k2").each_ref().map(String::as_str),
        |s, i| dhrl(s, i).map(|p| p[3]),
        |s, i, v| set_dhrl(s, i, 3, v),
    );
    per_axis(
        &mut out,
        numbered("k3").each_ref().map(String::as_str),
        |s, i| Some(s.controller.k3[i]),
        |s, i, v| s.controller.k3[i] = v,
    );
    per_axis(
        &mut out,
        numbered("mu").each_ref().map(String::as_str),
        |s, i| Some(s.controller.mu[i]),
        |s, i, v| s.controller.mu[i] = v,
    );
    out.push(param(
        "k",
        Box::new(|s| Some(s.controller.k)),
        Box::new(|s, v| s.controller.k = v),
    ));
    per_axis(
        &mut out,
        ["I_xx_nom", "I_yy_nom", "I_zz_nom"],
        |s, i| Some(s.controller.inertia_nominal[(i, i)]),
        |s, i, v| s.controller.inertia_nominal[(i, i)] = v,
    );
    out.push(param(
        "controller",
        Box::new(|s| Some(s.controller_kind.code() as f64)),
        Box::new(|s, v| {
            if let Some(k) = ControllerKind::from_number(v) {
                s.controller_kind = k;
            }
        }),
    ));
    out
}
