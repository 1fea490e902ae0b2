//! The host process's sandbox, entered after the plugin is loaded and constructed and before
//! it serves a call.

/// Enters the sandbox. What could not be applied is logged as a warning through the log pipe.
pub fn enter(_scratch: &std::path::Path) {
    // SAFETY: prctl with constant arguments.
    if unsafe { libc::prctl(libc::PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) } != 0 {
        super::serve::host_log(
            seahelm_plugin_api::LogLevel::Warn,
            &format!(
                "sandbox: no_new_privs refused: {}",
                std::io::Error::last_os_error()
            ),
        );
    }
}
