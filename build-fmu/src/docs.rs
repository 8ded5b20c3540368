//! `documentation/index.html` of an FMU: a guide for readers who never saw the paper (build-fmu/docs/,
//! with the gain table's "read by" column and the step-size table generated from the adapters' data),
//! the reference result with its plot, and the variable table generated from the adapter's table.

use quadrotor_fmu::fmi::contract::{CoSimModel, Start, VarType};
use quadrotor_fmu::fmi::description::unit_label;
use quadrotor_fmu::fmi::rules::{causality_name, variability_name};
use quadrotor_fmu::fmus::usde_smc_controller::{LoopBehaviour, STEP_LIMITS};
use quadrotor_fmu::model::closed_loop::Scenario;
use quadrotor_fmu::model::controller::ControllerKind;
use quadrotor_fmu::model::smc::GainUnits;
use quadrotor_fmu::text::number;

use crate::reference;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn start_text(s: Option<Start>) -> String {
    match s {
        None => String::new(),
        Some(Start::Real(v)) => format!("{v}"),
        Some(Start::Integer(v)) => format!("{v}"),
        Some(Start::Boolean(v)) => format!("{v}"),
        Some(Start::String(v)) => format!("{v:?}"),
    }
}

const CONVENTIONS: &str = include_str!("../docs/conventions.html");

/// The hand-written part of FMU `name`'s page.
fn guide(name: &str) -> String {
    match name {
        "QuadrotorAttitude" => [
            include_str!("../docs/QuadrotorAttitude.html"),
            CONVENTIONS,
            &step_sizes(),
        ]
        .concat(),
        "UsdeSmcController" => [
            &gains(include_str!("../docs/UsdeSmcController.html")),
            CONVENTIONS,
            &step_sizes(),
        ]
        .concat(),
        "AttitudeReference" => include_str!("../docs/AttitudeReference.html").to_owned(),
        "WindDisturbance" => include_str!("../docs/WindDisturbance.html").to_owned(),
        other => panic!("no documentation for {other}"),
    }
}

/// Fills the gain table's `{gains_<group>}` cells with the modes that read the group.
fn gains(page: &str) -> String {
    let mut page = page.to_owned();
    for group in ["a", "b", "k1", "k2", "k3", "mu", "k"] {
        let modes: Vec<String> = ControllerKind::ALL
            .iter()
            .filter(|kind| kind.gains_read().contains(&group))
            .map(|kind| format!("{} ({})", kind.code(), kind.name()))
            .collect();
        page = page.replace(&format!("{{gains_{group}}}"), &modes.join(", "));
    }
    assert!(!page.contains("{gains_"), "an unfilled gain cell");
    page
}

/// The measured step-size limits of the closed loop (checked by tests/step_limits.rs).
fn step_sizes() -> String {
    let mut rows = String::new();
    for order in [false, true] {
        let cells: Vec<String> = STEP_LIMITS
            .iter()
            .filter(|l| l.one_step_delayed == order)
            .map(|l| {
                let what = match l.behaviour {
                    LoopBehaviour::Tracks => "tracks (errors within 2&deg;)",
                    LoopBehaviour::LimitCycle => "limit cycle (bounded, errors beyond 2&deg;)",
                    LoopBehaviour::Diverges => "diverges (gimbal lock, a discarded step)",
                };
                format!("h = {} ms: {what}", l.h * 1e3)
            })
            .collect();
        let name = if order {
            "one-step-delayed: the controller gets the measurement of the previous communication point (masters that \
             exchange all values once per step, e.g. libcosim's fixed-step algorithm)"
        } else {
            "canonical: plant outputs at t &rarr; controller inputs &rarr; torque at t &rarr; plant inputs &rarr; both step"
        };
        rows.push_str(&format!("<tr><td>{name}</td><td>{}</td></tr>\n", cells.join("<br>")));
    }
    format!(
        "<h2>Communication step size</h2>\n<p>The paper runs at h = 1 ms; anything up to 10 ms behaves the same. How far the closed \
         loop of the paper's scenario (plant + controller with the default parameters, 60 s) can go, measured with this project's \
         Rust master on these FMUs (the largest step that still tracks over the last 30 s and the first that does not):</p>\n\
         <table><tr><th>connection order</th><th>measured</th></tr>\n{rows}</table>\n\
         <p>Stay well inside these limits: they are for this scenario, and a stronger disturbance or other gains move them.</p>\n"
    )
}

/// The reference-result section (`None`: the FMU was packaged without one, the linux64 library being absent).
/// Its sentences follow from the files: whether the FMU has inputs, how far its outputs drift from the
/// closed loop's when run alone.
fn reference_section(name: &str, files: Option<&reference::Files>) -> String {
    let Some(files) = files else {
        return "<h2>Reference result</h2>\n<p>Not included in this build (packaged without the linux64 binary).</p>\n"
            .into();
    };
    let interval = reference::INTERVAL;
    let closed_loop_ms = Scenario::paper_simulation(GainUnits::Rad).step * 1e3;
    let (input_link, input_arg, import, order) = match files.input {
        Some(_) => (
            format!(
                "the inputs it saw in the paper's closed loop, <a href=\"{name}_in.csv\"><code>{name}_in.csv</code></a> \
                 (the closed loop runs at {closed_loop_ms} ms; the file holds every {}th of its samples, one per {} ms), and ",
                (interval * 1e3 / closed_loop_ms).round(),
                interval * 1e3
            ),
            format!(", input=read_csv(\"documentation/{name}_in.csv\")"),
            "from fmpy.util import read_csv\n",
            "The inputs of each row are set at its time before the step that starts there; the outputs of each row \
             are read at its time after the step that ends there (the first row after initialisation)",
        ),
        None => (
            String::new(),
            String::new(),
            "",
            "The FMU has no inputs; the outputs of each row are read at its time after the step that ends there \
             (the first row after initialisation)",
        ),
    };
    format!(
        "<h2>Reference result</h2>\n<p>To check a master against this FMU: {input_link}the outputs the FMU gives {with}, \
         <a href=\"{name}_ref.csv\"><code>{name}_ref.csv</code></a>, over {duration} s with communication steps of \
         {ms} ms and the default parameters. {order}: the order of fmpy's <code>simulate_fmu</code>, which reproduces \
         the file exactly:</p>\n\
         <pre>from fmpy import simulate_fmu\n{import}\
         result = simulate_fmu(\"{name}.fmu\", stop_time={duration}, output_interval={interval}{input_arg})</pre>\n\
         {open_loop}<p><img src=\"{name}_ref.png\" alt=\"plot of the reference result\" style=\"max-width:100%\"></p>\n",
        with = if files.input.is_some() { "with them" } else { "alone" },
        open_loop = open_loop_sentence(files, interval),
        duration = reference::DURATION,
        ms = interval * 1e3,
    )
}

/// For an FMU with inputs: that it runs alone here, and how far its outputs end up from the closed
/// loop's (the largest drift of its attitude outputs in degrees, else of its other outputs).
fn open_loop_sentence(files: &reference::Files, interval: f64) -> String {
    if files.input.is_none() {
        return String::new();
    }
    let angle = |n: &str| ["phi", "theta", "psi"].contains(&n);
    let worst = |pick: &dyn Fn(&str) -> bool| {
        (files.drift.iter())
            .filter(|(n, ..)| pick(n))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .copied()
    };
    let how_far = match worst(&angle).or_else(|| worst(&|_| true)) {
        Some((n, d, _)) if angle(n) => format!(", {n} by up to {:.0}° over the minute", d.to_degrees()),
        Some((n, d, unit)) => format!(
            ", {n} by up to {} {unit} over the minute",
            number((d * 1e3).round() / 1e3)
        ),
        None => String::new(),
    };
    format!(
        "<p>The FMU runs alone here, its inputs replayed from the loop every {} ms instead of reacting to it, so its \
         outputs drift away from the closed loop's{how_far}, nothing correcting them: the files check how a master \
         feeds, steps and reads the FMU, not the closed loop.</p>\n",
        interval * 1e3
    )
}

/// The unit column of a variable: its unit, "1" for a dimensionless Real, nothing for the other
/// types (an Integer mode, a Boolean switch or a file name has no unit).
fn unit_cell(ty: VarType, unit: Option<String>) -> String {
    match (ty, unit) {
        (_, Some(unit)) => unit,
        (VarType::Real, None) => "1".to_owned(),
        (_, None) => String::new(),
    }
}

/// The HTML page for FMU `M`.
pub fn index_html<M: CoSimModel>(reference: Option<&reference::Files>) -> String {
    let mut rows = String::new();
    for v in M::variables() {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            v.value_reference,
            causality_name(v.causality),
            variability_name(v.variability),
            VarType::of(&v.access).label(),
            unit_cell(VarType::of(&v.access), v.unit.map(unit_label).or_else(|| M::unit_note(v.name))),
            escape(&start_text(v.start)),
            escape(v.description)
        ));
    }
    let name = M::MODEL_IDENTIFIER;
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{name}</title>\n\
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto;line-height:1.4}}table{{border-collapse:collapse}}\
td,th{{border:1px solid #999;padding:2px 6px;text-align:left;vertical-align:top}}pre{{background:#f4f4f4;padding:6px}}</style></head><body>\n\
<h1>{name}</h1>\n<p>{desc}</p>\n\
<p>Co-Simulation FMU built by quadrotor-fmu, in two archives of one binary per platform: <code>{name}.fmu</code> (FMI 2.0, \
GUID <code>{guid}</code>) and <code>fmi3/{name}.fmu</code> (FMI 3.0, the same string as its instantiation token). Both have \
the variables below with the same names, value references, units, start values and bounds (the types are FMI 2.0's Real, \
Integer, Boolean, String: FMI 3.0's Float64, Int32, Boolean, String); FMI 3.0 adds the independent variable <code>time</code> \
(value reference 1000000). Tested with fmpy (both versions), this project's Rust master (both), its portable C master on \
Linux and under wine64 (both), FMI Library 3.0.4 (FMI 3.0), libcosim and OMSimulator (FMI 2.0).</p>\n\
{guide}\
{reference}\
<h2>Variables</h2>\n<table><tr><th>name</th><th>value reference</th><th>causality</th><th>variability</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n\
{rows}</table>\n\
<h2>The paper</h2>\n<p>The controller and the scenario are those of <i>USDE-based Continuous Sliding Mode Control for Quadrotor \
Attitude Regulation: Method and Application</i>; equation, table and section numbers in parentheses refer to it. You do not \
need it to use these FMUs.</p>\n</body></html>\n",
        desc = escape(M::DESCRIPTION),
        guid = escape(M::GUID),
        guide = guide(name),
        reference = reference_section(name, reference),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadrotor_fmu::fmus::WindDisturbance;

    /// The table row of variable `name` on the page of FMU `M`.
    fn row<M: CoSimModel>(name: &str) -> String {
        let page = index_html::<M>(None);
        let start = page.find(&format!("<tr><td><code>{name}</code>")).expect("a row");
        page[start..].lines().next().unwrap_or_default().to_owned()
    }

    fn files(input: bool, drift: Vec<(&'static str, f64, &'static str)>) -> reference::Files {
        reference::Files {
            input: input.then(String::new),
            result: String::new(),
            plot_png: Vec::new(),
            drift,
        }
    }

    #[test]
    fn the_reference_text_follows_from_the_files() {
        // The plant: its largest attitude drift, in degrees, whatever its rates do.
        let plant = files(
            true,
            vec![("phi", 0.1, "rad"), ("psi", 2.74, "rad"), ("r", 9.0, "rad/s")],
        );
        let text = reference_section("QuadrotorAttitude", Some(&plant));
        assert!(
            text.contains("drift away from the closed loop's, psi by up to 157° over the minute"),
            "{text}"
        );
        assert!(
            text.contains("(the closed loop runs at 1 ms; the file holds every 10th of its samples, one per 10 ms)")
        );
        // The controller: its torques, in their unit.
        let controller = files(true, vec![("M_x", 0.25, "N.m"), ("M_z", 0.8179749, "N.m")]);
        let text = reference_section("UsdeSmcController", Some(&controller));
        assert!(text.contains("M_z by up to 0.818 N.m over the minute"), "{text}");
        // An FMU without inputs has no input file, no replay and says so.
        let text = reference_section("WindDisturbance", Some(&files(false, vec![])));
        assert!(
            text.contains("The FMU has no inputs;") && text.contains("the outputs the FMU gives alone,"),
            "{text}"
        );
        assert!(
            !text.contains("_in.csv") && !text.contains("replayed") && !text.contains("inputs of each row"),
            "{text}"
        );
    }

    #[test]
    fn only_real_variables_show_a_unit() {
        assert!(row::<WindDisturbance>("D_x").contains("<td>Real</td><td>N.m</td>"));
        assert!(row::<WindDisturbance>("seed").contains("<td>Integer</td><td></td>"));
        assert!(row::<WindDisturbance>("csv_file").contains("<td>String</td><td></td>"));
    }

    #[test]
    fn a_gain_whose_unit_follows_gain_units_shows_both_as_its_description_says() {
        use quadrotor_fmu::fmus::usde_smc_controller::GAIN_UNITS_OF;
        use quadrotor_fmu::fmus::UsdeSmcController;
        let mut shown = 0;
        for v in UsdeSmcController::variables() {
            let Some(note) = UsdeSmcController::unit_note(v.name) else {
                continue;
            };
            assert!(v.unit.is_none(), "{}: declares a unit and a note", v.name);
            let page = index_html::<UsdeSmcController>(None);
            let row = format!(
                "<tr><td><code>{}</code></td><td>{}</td><td>parameter</td><td>tunable</td><td>Real</td><td>{note}</td>",
                v.name, v.value_reference
            );
            assert!(page.contains(&row), "{}: no {row}", v.name);
            assert!(
                v.description.contains(&note),
                "{}: the description does not say {note:?}",
                v.name
            );
            shown += 1;
        }
        assert_eq!(shown, 5, "a, b, k1_1..3 ({GAIN_UNITS_OF:?})");
        assert!(row::<UsdeSmcController>("mu_1").contains("<td>Real</td><td>1/s</td>"));
    }
}
