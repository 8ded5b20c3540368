//! `documentation/index.html` of an FMU, generated from its adapter's variable table.

use quadrotor_fmu::fmi2::contract::{CoSimModel, Start};
use quadrotor_fmu::fmi2::description::unit_label;
use quadrotor_fmu::fmi2::rules::{causality_name, type_name};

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

const STEP_SEMANTICS: &str = "<p>Co-Simulation, any communication step h &gt; 0 (<code>canHandleVariableCommunicationStepSize</code>). \
Inputs are held constant over each step [t, t+h). The canonical closed-loop step of a master, at each communication point t: \
get the plant outputs &rarr; set the controller inputs (measurement and command at t) &rarr; get the controller torque M \
&rarr; set the plant inputs M and D(t) &rarr; <code>fmi2DoStep</code> both over [t, t+h).</p>\
<p><b>QuadrotorAttitude</b> integrates eq. (1) exactly to t+h (classical RK4, substeps no longer than <code>h_max</code>); \
its outputs have no direct feedthrough. It returns <code>fmi2Discard</code> when the pitch angle reaches &plusmn;89&deg; (gimbal lock). \
The work of one step is capped at 100&nbsp;000 substeps, so h &le; 100&nbsp;000&middot;<code>h_max</code> (100 s at the default \
h_max = 1 ms; h_max &ge; 1 &micro;s): a longer step, e.g. one given in nanoseconds by mistake, is refused with <code>fmi2Error</code> \
naming h, h_max and the cap, and the instance is left unchanged.</p>\
<p><b>AttitudeReference</b> and <b>WindDisturbance</b> have no inputs: their outputs at a communication point t are the command \
(with closed-form first and second derivatives) and the disturbance torque at t, named exactly like the controller's command inputs \
and the plant's disturbance inputs, so a master wires them by name and reads them first. WindDisturbance sums sinusoids, a (1 &minus; cos) \
gust, a seeded Gauss&ndash;Markov turbulence (discretised exactly: its statistics do not depend on h) and a CSV table \
<code>time,D_x,D_y,D_z</code> (<code>csv_file</code>, absolute or relative to the FMU's resources folder; at most 4 MiB and 20&nbsp;000 rows, \
read at initialisation; a missing or malformed file fails it with the file and the line).</p>\
<p>Every FMU accepts a serialized FMU state (<code>fmi2DeSerializeFMUstate</code>, at most 1 MiB) only if it passes the same checks \
as parameters and initial values (finite, within bounds, every size and derived quantity what the parameters imply); \
otherwise <code>fmi2Error</code> with a message naming the field, and nothing changes.</p>\
<p><b>UsdeSmcController</b>: M is a direct-feedthrough function of the current inputs and the USDE filter states (read M after \
setting the inputs at t, no extra delay); <code>fmi2DoStep(t, h)</code> advances the USDE filters (5) over [t, t+h) with those \
inputs and that M, discretised exactly (e<sup>&minus;h/k</sup>). Works for any h in [0.1 ms, 10 ms]. \
The double hyperbolic reaching law is implemented in its odd form &minus;k1&middot;tanh(a&middot;s) &minus; k2&middot;s&middot;cosh(b&middot;s): \
eq. (13) as printed (with |s|) would push s away from zero for s &lt; 0.</p>";

/// The HTML page for FMU `M`.
pub fn index_html<M: CoSimModel>() -> String {
    let mut rows = String::new();
    for v in M::variables() {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            v.value_reference,
            causality_name(v.causality),
            type_name(&v.access),
            v.unit.map_or_else(|| "1".to_owned(), unit_label),
            escape(&start_text(v.start)),
            escape(v.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{name}</title>\n\
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}table{{border-collapse:collapse}}\
td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style></head><body>\n\
<h1>{name}</h1>\n<p>{desc}</p>\n\
<p>FMI 2.0 Co-Simulation FMU built by quadrotor-fmu. GUID <code>{guid}</code>. Units are SI (angles in rad with display unit deg).</p>\n\
<p>Reference: <i>USDE-based Continuous Sliding Mode Control for Quadrotor Attitude Regulation: Method and Application</i> \
(unknown system dynamics estimator, double hyperbolic reaching law); equation numbers below refer to that paper.</p>\n\
<h2>Step semantics</h2>\n{STEP_SEMANTICS}\n\
<h2>Variables</h2>\n<table><tr><th>name</th><th>value reference</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n\
{rows}</table>\n</body></html>\n",
        name = escape(M::MODEL_IDENTIFIER),
        desc = escape(M::DESCRIPTION),
        guid = escape(M::GUID),
    )
}
