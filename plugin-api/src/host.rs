//! Services the executive passes to a plugin at construction.
//!
//! `tracing` events emitted inside a cdylib are lost (each `.so` carries its own
//! tracing-core), so a plugin logs through this callback instead; the executive re-emits each
//! line through its own `tracing`, tagged with the plugin id.

use abi_stable::{std_types::RStr, StableAbi};

#[repr(u8)]
#[derive(StableAbi, Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum LogLevel {
    Error = 0,
    Warn = 1,
    Info = 2,
    Debug = 3,
    Trace = 4,
}

/// Host callbacks. Called from the thread that called the plugin; the host's implementation
/// must not block on the tick path (it formats into the log only at the level enabled).
#[repr(C)]
#[derive(StableAbi, Clone, Copy)]
pub struct HostServices {
    /// Write one log line on behalf of `plugin_id`.
    pub log: extern "C" fn(level: LogLevel, plugin_id: RStr<'_>, message: RStr<'_>),
}

extern "C" fn discard(_: LogLevel, _: RStr<'_>, _: RStr<'_>) {}

impl HostServices {
    /// Services that drop every log line (unit tests of a plugin without a host).
    pub const SILENT: HostServices = HostServices { log: discard };
}

impl std::fmt::Debug for HostServices {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("HostServices")
    }
}

/// A plugin's handle on the host log, bound to its id.
#[derive(Debug, Clone, Copy)]
pub struct Logger {
    host: HostServices,
    plugin_id: &'static str,
}

impl Logger {
    pub fn new(host: HostServices, plugin_id: &'static str) -> Logger {
        Logger { host, plugin_id }
    }

    pub fn log(&self, level: LogLevel, message: &str) {
        (self.host.log)(
            level,
            RStr::from_str(self.plugin_id),
            RStr::from_str(message),
        );
    }

    pub fn error(&self, message: &str) {
        self.log(LogLevel::Error, message)
    }

    pub fn warn(&self, message: &str) {
        self.log(LogLevel::Warn, message)
    }

    pub fn info(&self, message: &str) {
        self.log(LogLevel::Info, message)
    }

    pub fn debug(&self, message: &str) {
        self.log(LogLevel::Debug, message)
    }
}

/// What a plugin receives at construction besides its parameters.
#[derive(Debug, Clone, Copy)]
pub struct Context {
    pub log: Logger,
}
