//! The allocation probe (`tools/alloc-probe`) as the child sees it: four functions found with
//! `dlsym` in the process, present only when the parent put the probe in `LD_PRELOAD`.

use std::ffi::CStr;
use std::sync::OnceLock;

/// File name of the probe library, looked for beside the `seahelm` executable.
pub const PROBE_FILE: &str = "libseahelm_alloc_probe.so";
/// Overrides where the probe library is.
pub const PROBE_ENV: &str = "SEAHELM_ALLOC_PROBE";

#[derive(Clone, Copy)]
pub struct Probe {
    arm: extern "C" fn(),
    disarm: extern "C" fn(),
    allocations: extern "C" fn() -> u64,
    frees: extern "C" fn() -> u64,
}

fn sym(name: &CStr) -> Option<*mut libc::c_void> {
    // SAFETY: dlsym with RTLD_DEFAULT and a NUL-terminated name has no preconditions.
    let p = unsafe { libc::dlsym(libc::RTLD_DEFAULT, name.as_ptr()) };
    (!p.is_null()).then_some(p)
}

impl Probe {
    /// The probe, if it is loaded in this process.
    pub fn get() -> Option<Probe> {
        static PROBE: OnceLock<Option<Probe>> = OnceLock::new();
        *PROBE.get_or_init(|| {
            let arm = sym(c"seahelm_alloc_probe_arm")?;
            let disarm = sym(c"seahelm_alloc_probe_disarm")?;
            let allocations = sym(c"seahelm_alloc_probe_allocations")?;
            let frees = sym(c"seahelm_alloc_probe_frees")?;
            // SAFETY: these symbols are the probe's `extern "C"` functions of exactly these
            // signatures (tools/alloc-probe/src/lib.rs).
            unsafe {
                Some(Probe {
                    arm: std::mem::transmute::<*mut libc::c_void, extern "C" fn()>(arm),
                    disarm: std::mem::transmute::<*mut libc::c_void, extern "C" fn()>(disarm),
                    allocations: std::mem::transmute::<*mut libc::c_void, extern "C" fn() -> u64>(
                        allocations,
                    ),
                    frees: std::mem::transmute::<*mut libc::c_void, extern "C" fn() -> u64>(frees),
                })
            }
        })
    }

    pub fn missing_reason() -> String {
        format!(
            "not run: the allocation probe is not loaded ({PROBE_FILE} was not found beside the \
             seahelm executable; build it with `cargo build -p seahelm-alloc-probe`, or set \
             {PROBE_ENV})"
        )
    }

    pub fn arm(&self) {
        (self.arm)()
    }
    pub fn disarm(&self) {
        (self.disarm)()
    }
    pub fn allocations(&self) -> u64 {
        (self.allocations)()
    }
    pub fn frees(&self) -> u64 {
        (self.frees)()
    }
}
