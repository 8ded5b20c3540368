//! The baselines on the paper scenario (library closed loop): each converges, and the paper's
//! qualitative claims that can be checked hold — the sliding-mode observer's switching injection makes
//! the CNTSMC torque chatter, the DHRL-USDE scheme's torque is as smooth as the smoothest baseline.

use quadrotor_fmu::model::closed_loop::{run, MeasurementNoise, Scenario};
use quadrotor_fmu::model::controller::ControllerKind;
use quadrotor_fmu::model::metrics::AxisMetrics;
use quadrotor_fmu::model::smc::GainUnits;

fn metrics(kind: ControllerKind, edit: impl Fn(&mut Scenario)) -> [AxisMetrics; 3] {
    let mut scn = Scenario::paper_simulation(GainUnits::Rad);
    scn.duration = 20.0;
    scn.controller_kind = kind;
    edit(&mut scn);
    run(&scn).unwrap_or_else(|e| panic!("{}: {e}", kind.name())).metrics()
}

#[test]
fn every_controller_converges_on_the_paper_scenario() {
    for kind in ControllerKind::ALL {
        let m = metrics(kind, |_| {});
        for (i, a) in m.iter().enumerate() {
            let conv = a.conv_time.unwrap_or(f64::INFINITY);
            assert!(conv < 1.5, "{} axis {}: convergence {conv} s", kind.name(), i + 1);
            assert!(
                a.std_ss < 0.6,
                "{} axis {}: steady std {} deg",
                kind.name(),
                i + 1,
                a.std_ss
            );
        }
    }
}

#[test]
fn sliding_mode_observer_chatters_and_the_proposed_scheme_does_not() {
    let tv = |kind| metrics(kind, |_| {}).iter().map(|a| a.tv).sum::<f64>();
    let (proposed, smo, sto, pid) = (
        tv(ControllerKind::UsdeSmc),
        tv(ControllerKind::CntsmcSmo),
        tv(ControllerKind::CntsmcSto),
        tv(ControllerKind::CascadePid),
    );
    assert!(smo > 1000.0 * proposed, "SMO TV {smo} vs proposed {proposed}");
    assert!(sto > 5.0 * proposed, "STO TV {sto} vs proposed {proposed}");
    assert!(proposed < 1.2 * pid, "proposed TV {proposed} vs cascade PID {pid}");
}

#[test]
fn every_controller_survives_imu_noise_at_4_ms() {
    for kind in ControllerKind::ALL {
        let m = metrics(kind, |s| {
            s.step = 0.004;
            s.noise = Some(MeasurementNoise {
                seed: 11,
                attitude_std: 0.1f64.to_radians(),
                rate_std: 0.1f64.to_radians(),
            });
        });
        for a in &m {
            assert!(
                a.conv_time.is_some_and(|t| t < 2.0) && a.std_ss < 1.5,
                "{}: {a:?}",
                kind.name()
            );
        }
    }
}
