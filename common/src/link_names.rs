//! The names a vehicle link is configured with, and ROS 2's rules for them: an endpoint
//! `tcp/HOST:PORT`, fully qualified topic names (`/seahelm/imu`), node names and message type
//! names. The vehicle file's `link:` section is checked by these rules when it is loaded, and
//! the link checks what it is given by the same ones.

/// What is wrong with a name given to the link.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NameError {
    #[error(
        "`{0}` is not a fully qualified ROS topic name: expected `/` then parts of letters, digits and `_` (not starting with a digit), separated by `/`"
    )]
    Topic(String),
    #[error("`{0}` is not a ROS node name: letters, digits and `_`, not starting with a digit")]
    Node(String),
    #[error("`{0}` is not a ROS message type name: expected `package/msg/Name`")]
    Type(String),
    #[error("`{0}` is not a link endpoint: expected tcp/HOST:PORT, e.g. tcp/127.0.0.1:7447")]
    Endpoint(String),
}

/// A ROS name token: letters, digits and `_`, not starting with a digit.
pub fn is_token(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Checks a fully qualified topic name (`/seahelm/imu`): no empty part, no `__` (ROS
/// reserves it).
pub fn check_topic(topic: &str) -> Result<(), NameError> {
    let err = || NameError::Topic(topic.to_string());
    let rest = topic.strip_prefix('/').ok_or_else(err)?;
    if rest.is_empty() || rest.contains("__") || !rest.split('/').all(is_token) {
        return Err(err());
    }
    Ok(())
}

/// Checks a node name (`seahelm`).
pub fn check_node(name: &str) -> Result<(), NameError> {
    if is_token(name) {
        Ok(())
    } else {
        Err(NameError::Node(name.to_string()))
    }
}

/// Checks an endpoint: `tcp/HOST:PORT`, a non-empty host, a port 0–65535, no white space.
pub fn check_endpoint(s: &str) -> Result<(), NameError> {
    let bad = || NameError::Endpoint(s.to_string());
    let rest = s.strip_prefix("tcp/").ok_or_else(bad)?;
    let (host, port) = rest.rsplit_once(':').ok_or_else(bad)?;
    if host.is_empty() || port.parse::<u16>().is_err() || s.contains(char::is_whitespace) {
        return Err(bad());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_ros_rules() {
        assert!(check_topic("/seahelm/imu").is_ok());
        assert!(check_topic("/auv_1/nav").is_ok());
        for bad in ["seahelm", "/", "/a//b", "/a/", "/1a", "/a__b", "/a-b"] {
            assert_eq!(check_topic(bad), Err(NameError::Topic(bad.into())), "{bad}");
        }
        assert!(check_node("seahelm").is_ok());
        assert!(check_node("9lives").is_err());
    }

    #[test]
    fn endpoints_are_tcp_host_port() {
        assert!(check_endpoint("tcp/127.0.0.1:7447").is_ok());
        assert!(check_endpoint("tcp/vehicle.local:7447").is_ok());
        for bad in [
            "127.0.0.1:7447",
            "tcp/:7447",
            "tcp/host",
            "tcp/host:70000",
            "tcp/a b:1",
        ] {
            assert!(check_endpoint(bad).is_err(), "{bad}");
        }
    }
}
