//! Issue 15 item 3: the servo is designed to the settling requirement. The rudder's settling
//! time swept from 0.76 s to 0.90 s (spur gears, the published method's nominal scope; the
//! tightest passing requirement also over the whole envelope): every requirement at or above
//! the settling floor (`sizing::reference::settling_floor`, the rule the controller design uses
//! too) sizes a design that passes, the mass does not grow as the requirement loosens, and
//! every requirement below the floor is exit 3, kinematics, naming the floor and the
//! requirement.

use crate::common::catalogs;
use ema_size::catalog::GearType;
use ema_size::requirements::{Requirements, rudder};
use ema_size::sizing::outcome::Scope;
use ema_size::sizing::{self, Cause, SizingError, reference};

fn case(settling: f64) -> Requirements {
    let mut req = rudder();
    req.settling_time = settling;
    req.gear_types = vec![GearType::Spur];
    req
}

#[test]
fn the_settling_requirement_is_met_down_to_the_floor_and_refused_below_it() {
    let (c, f) = catalogs();
    let floor = reference::settling_floor(&rudder());
    eprintln!("settling floor {floor:.4} s");
    assert!(floor > 0.76 && floor < 0.85, "{floor}");
    let mut passing: Vec<(f64, f64)> = Vec::new();
    for k in 0..=14 {
        let settling = 0.76 + 0.01 * k as f64;
        let req = case(settling);
        match sizing::size_in(&req, c, f, Scope::Nominal) {
            Ok(o) => {
                let d = o.chosen();
                eprintln!(
                    "{settling:.2} s: {:.2} kg, settles in {:.4} s, pass {}",
                    d.total_mass, d.verification.settling_time_s, d.verification.pass
                );
                assert!(
                    settling >= floor,
                    "{settling} s sized below the floor {floor} s"
                );
                assert!(
                    d.verification.pass,
                    "{settling} s: {:?}",
                    d.verification.checks
                );
                passing.push((settling, d.total_mass));
            }
            Err(e) => {
                eprintln!("{settling:.2} s: {e}");
                assert!(
                    settling < floor,
                    "{settling} s above the floor {floor} s: {e}"
                );
                let SizingError::Infeasible { cause, detail, .. } = &e else {
                    panic!("{e:?}")
                };
                assert_eq!(*cause, Cause::Kinematics, "{e}");
                assert!(detail.contains(&format!("{floor:.3} s")), "{detail}");
                assert!(detail.contains(&format!("{settling:.3} s")), "{detail}");
            }
        }
    }
    // no dead band: the first grid point above the floor (within 0.01 s, 1.2 % of it) passes,
    // and a looser requirement never needs a heavier actuator
    assert!(passing[0].0 < floor + 0.01, "{passing:?}");
    for w in passing.windows(2) {
        assert!(w[1].1 <= w[0].1 + 1e-9, "{passing:?}");
    }
    // the tightest passing requirement over the whole envelope
    let tightest = case(passing[0].0);
    let o = sizing::size_in(&tightest, c, f, Scope::Envelope).expect("sizes over the envelope");
    let v = &o.chosen().verification;
    assert!(v.pass, "{:?}", v.checks);
}
