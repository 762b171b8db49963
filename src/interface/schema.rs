//! Message schemas: the `.msg` text of a type, its dependencies, and the `ros2msg` schema data
//! that rosbag2 writes into MCAP files; plus a small `.msg` parser used to check the Rust
//! mirrors against the texts.

/// One ROS 2 message type: its name, its `.msg` text and the message types its fields use.
///
/// `deps` lists the direct dependencies; their order does not matter (the schema data sorts
/// them by name, as rosbag2 does).
#[derive(Debug)]
pub struct MessageSchema {
    /// Full ROS 2 type name, `package/msg/Type`, e.g. `mats_msgs/msg/VehicleState`.
    pub name: &'static str,
    /// The `.msg` text, verbatim.
    pub text: &'static str,
    /// Message types used by the fields, directly (not transitively).
    pub deps: &'static [&'static MessageSchema],
}

/// The line rosbag2 puts between the definitions of a `ros2msg` schema: 80 `=`.
const DELIMITER: &str = "================================================================================";

/// Field types that are not messages.
const PRIMITIVE_TYPES: [&str; 14] = [
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
    "uint64", "string",
];

impl MessageSchema {
    /// The package name, e.g. `mats_msgs`.
    pub fn package(&self) -> &'static str {
        self.name.split('/').next().unwrap_or(self.name)
    }

    /// The bare type name, e.g. `VehicleState`.
    pub fn type_name(&self) -> &'static str {
        self.name.rsplit('/').next().unwrap_or(self.name)
    }

    /// The `package/Type` form used inside `.msg` texts and on `MSG:` lines.
    pub fn short_name(&self) -> String {
        format!("{}/{}", self.package(), self.type_name())
    }

    /// The MCAP schema data for encoding `ros2msg`, built the way rosbag2 builds it: this
    /// type's text, then every dependency once, depth first, each as
    /// `"\n" + 80 × "=" + "\nMSG: pkg/Type\n" + text`, the dependencies of each type taken in
    /// sorted name order.
    pub fn ros2msg_data(&self) -> String {
        let mut out = String::with_capacity(4 * self.text.len());
        let mut seen: Vec<&'static str> = Vec::new();
        out.push_str(self.text);
        append_deps(self, &mut out, &mut seen);
        out
    }

    /// All types this one depends on, transitively, each once, in schema-data order.
    pub fn all_deps(&self) -> Vec<&'static MessageSchema> {
        let mut seen: Vec<&'static str> = Vec::new();
        let mut out = Vec::new();
        collect_deps(self, &mut seen, &mut out);
        out
    }
}

fn sorted_deps(schema: &MessageSchema) -> Vec<&'static MessageSchema> {
    let mut deps: Vec<&'static MessageSchema> = schema.deps.to_vec();
    deps.sort_by_key(|d| d.short_name());
    deps
}

fn append_deps(schema: &MessageSchema, out: &mut String, seen: &mut Vec<&'static str>) {
    for dep in sorted_deps(schema) {
        if seen.contains(&dep.name) {
            continue;
        }
        seen.push(dep.name);
        out.push('\n');
        out.push_str(DELIMITER);
        out.push_str("\nMSG: ");
        out.push_str(&dep.short_name());
        out.push('\n');
        out.push_str(dep.text);
        append_deps(dep, out, seen);
    }
}

fn collect_deps(schema: &MessageSchema, seen: &mut Vec<&'static str>, out: &mut Vec<&'static MessageSchema>) {
    for dep in sorted_deps(schema) {
        if !seen.contains(&dep.name) {
            seen.push(dep.name);
            out.push(dep);
            collect_deps(dep, seen, out);
        }
    }
}

/// A field of a parsed `.msg` text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MsgField {
    /// Type with any array suffix; message types normalised to `package/Type`, e.g.
    /// `float64[3]`, `geometry_msgs/Quaternion`, `bool[]`.
    pub ty: String,
    /// Field name.
    pub name: String,
    /// Default value text, if the definition gives one.
    pub default: Option<String>,
}

/// A constant of a parsed `.msg` text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MsgConstant {
    /// Primitive type, e.g. `uint8`.
    pub ty: String,
    /// Constant name, e.g. `PHASE_START`.
    pub name: String,
    /// Value text, e.g. `0`.
    pub value: String,
}

/// A `.msg` text split into fields and constants.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct MsgDefinition {
    /// Fields in definition order.
    pub fields: Vec<MsgField>,
    /// Constants in definition order.
    pub constants: Vec<MsgConstant>,
}

/// Why a `.msg` line could not be parsed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum MsgParseError {
    /// A line had a type but no field or constant name.
    #[error("line {line}: expected `TYPE NAME` or `TYPE NAME=VALUE`, found {text:?}")]
    Malformed {
        /// 1-based line number.
        line: usize,
        /// The offending line.
        text: String,
    },
}

/// The base type of a field type: without array suffix or string bound.
fn base_type(ty: &str) -> &str {
    let no_array = ty.split('[').next().unwrap_or(ty);
    no_array.split("<=").next().unwrap_or(no_array)
}

/// Normalises a message-type reference found in package `package` to `package/Type`
/// (`Point` → `geometry_msgs/Point`, `std_msgs/msg/Header` → `std_msgs/Header`); primitive
/// types are returned unchanged. Array suffixes are kept.
fn normalise_type(ty: &str, package: &str) -> String {
    let base = base_type(ty);
    let suffix = &ty[base.len()..];
    if PRIMITIVE_TYPES.contains(&base) {
        return ty.to_string();
    }
    let parts: Vec<&str> = base.split('/').collect();
    match parts.as_slice() {
        [t] => format!("{package}/{t}{suffix}"),
        [p, "msg", t] => format!("{p}/{t}{suffix}"),
        _ => ty.to_string(),
    }
}

/// Parses a `.msg` text of package `package` into fields and constants, following the ROS 2
/// interface rules: `#` starts a comment (except inside a string constant's value), a line is
/// `TYPE NAME [DEFAULT]` or `TYPE NAME=VALUE`.
pub fn parse_msg(text: &str, package: &str) -> Result<MsgDefinition, MsgParseError> {
    let mut def = MsgDefinition::default();
    for (i, raw) in text.lines().enumerate() {
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let (ty, rest) = match trimmed.split_once(char::is_whitespace) {
            Some((t, r)) => (t, r.trim_start()),
            None => return Err(MsgParseError::Malformed { line: i + 1, text: raw.to_string() }),
        };
        let is_string = base_type(ty) == "string";
        let name_end = rest.find(|c: char| c.is_whitespace() || c == '=').unwrap_or(rest.len());
        let name = &rest[..name_end];
        let after = rest[name_end..].trim_start();
        if name.is_empty() || name.starts_with('#') {
            return Err(MsgParseError::Malformed { line: i + 1, text: raw.to_string() });
        }
        if let Some(value) = after.strip_prefix('=') {
            // String constants take the rest of the line verbatim; others end at a comment.
            let value = if is_string { value.trim() } else { strip_comment(value) };
            def.constants.push(MsgConstant { ty: ty.to_string(), name: name.to_string(), value: value.to_string() });
        } else {
            let default = strip_comment(after);
            def.fields.push(MsgField {
                ty: normalise_type(ty, package),
                name: name.to_string(),
                default: (!default.is_empty()).then(|| default.to_string()),
            });
        }
    }
    Ok(def)
}

fn strip_comment(s: &str) -> &str {
    s.split('#').next().unwrap_or("").trim()
}

impl MsgDefinition {
    /// The message types the fields use, as `package/Type`, each once, sorted.
    pub fn dependencies(&self) -> Vec<String> {
        let mut deps: Vec<String> = self
            .fields
            .iter()
            .map(|f| base_type(&f.ty).to_string())
            .filter(|b| !PRIMITIVE_TYPES.contains(&b.as_str()))
            .collect();
        deps.sort();
        deps.dedup();
        deps
    }
}
