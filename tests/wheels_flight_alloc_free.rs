//! A warmed-up controller tick with reaction wheels (allocation, null-space
//! law, desaturation) allocates nothing more than without them: 0 with the
//! LQR law, exactly clarabel's one per MPC tick (see tests/alloc_free_tick.rs),
//! counted by a global allocator over a thread-local window.

use finepoint_msgs::{Command, Estimate};
use finepoint_runtime::nodes::ControllerNode;
use finepoint_runtime::scenario::parse_scenario;
use nalgebra::{UnitQuaternion, Vector3};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            COUNT.with(|n| n.set(n.get() + 1));
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            COUNT.with(|n| n.set(n.get() + 1));
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations(f: impl FnOnce()) -> u64 {
    COUNT.with(|n| n.set(0));
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    COUNT.with(|n| n.get())
}

#[test]
fn warmed_up_wheel_ticks_do_not_allocate() {
    for (name, clarabel_allocs) in [("paper-demo", 1), ("lqr-baseline", 0)] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(format!("{name}.toml"));
        let text = std::fs::read_to_string(path).unwrap().replace("plant_step_s = 0.01", "plant_step_s = 0.001")
            + "\n[actuator]\nkind = \"reaction_wheels\"\n[actuator.wheels]\nlayout = \"pyramid\"\n[actuator.magnetorquer]\n";
        let scn = parse_scenario(&text, Path::new("wheels.toml")).unwrap();
        let mut ctl = ControllerNode::from_scenario(&scn).unwrap();
        let mut cmd = Command::default();
        let mut tick = |k: u64, cmd: &mut Command| {
            let q = scn.target.attitude() * UnitQuaternion::from_scaled_axis(Vector3::new(2e-5, -1e-5, 3e-6) * (k as f64).sin());
            let e = Estimate {
                tick: k,
                valid: 1,
                q_bn: [q.w, q.i, q.j, q.k],
                omega_b_rad_s: [1e-6, 0.0, -1e-6],
                wheel_speed_rad_s: [120.0 + k as f64, -90.0, 100.0, -110.0],
                magnetic_field_b_t: [2e-5, -1e-5, 3e-5],
                wheel_count: 4,
                magnetic_field_valid: 1,
                ..Default::default()
            };
            ctl.handle_into(&e, cmd);
        };
        for k in 0..20 {
            tick(k, &mut cmd);
        }
        for k in 20..40 {
            let n = allocations(|| tick(k, &mut cmd));
            assert_eq!(n, clarabel_allocs, "{name} tick {k}: {n} allocations");
            assert!(cmd.wheel_torque_nm.iter().all(|t| *t != 0.0) && cmd.dipole_b_am2 != [0.0; 3], "{name}: wheels commanded");
        }
    }
}
