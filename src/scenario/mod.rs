//! Runs as files: a scenario is one simulation command and its settings, read from TOML
//! (`gaitlab walk --config walk.toml`, `gaitlab run walk.toml`), overridden key by key
//! (`--set gait.stiffness=25000`, or the commands' flags, which are shortcuts for their
//! common keys), validated once, run, and echoed whole in the run's JSON under `scenario`,
//! so a run replays from its own output.
//!
//! Each command's settings are one plain struct with serde defaults and unknown keys
//! refused (`contact`, `reduced`, `balance`, `stepping`, `walk`); [`command_of`] reads the
//! choice of command. A file names its command with `command = "walk"`; the keys the user
//! gave (file and overrides) are kept beside the parsed value ([`Given`]), because a key
//! that does not apply to the chosen mode is an error, not silently ignored.
//!
//! Shipped presets are in `scenarios/` at the repository's top; sweeps over any keys are
//! `crate::sweep`.

pub mod balance;
pub mod contact;
pub mod reduced;
pub mod stepping;
pub mod trajectory;
pub mod walk;

use std::collections::BTreeSet;
use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

/// What can be wrong with a scenario. Every message names the file or override, the key and
/// the value.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("{file}: cannot read: {message}")]
    Io { file: String, message: String },
    /// TOML or serde: the message carries the line, the key and what was expected.
    #[error("{source_name}: {message}")]
    Parse { source_name: String, message: String },
    #[error(
        "{source_name}: `command = \"{found}\"`, but this is `gaitlab {expected}` (run it with `gaitlab run`, or with `gaitlab {found}`)"
    )]
    WrongCommand { source_name: String, found: String, expected: String },
    #[error("--set {text}: {reason}")]
    BadOverride { text: String, reason: String },
    #[error("`{key}` does not apply to {what}")]
    NotApplicable { key: String, what: String },
    #[error("{0}")]
    Invalid(String),
    #[error(transparent)]
    Range(#[from] crate::range::OutOfRange),
}

pub type Result<T> = std::result::Result<T, ScenarioError>;

/// The settings of one command, as a file holds them.
pub trait Settings: Serialize + DeserializeOwned + Default + Clone {
    /// The command's name (`walk`), also the value of the file's `command` key.
    const COMMAND: &'static str;
    /// Refuses values out of range and keys (`given`, as `a.b` paths) that do not apply.
    fn validate(&self, given: &Given) -> Result<()>;
    /// The keys that do not apply to these settings (their mode's), left out of the echo so
    /// that the echo, read back, is valid and runs the same.
    fn inapplicable(&self) -> Vec<&'static str> {
        Vec::new()
    }
    /// The effective settings as the run's JSON `scenario` echoes them, with their
    /// `command`.
    fn echo(&self) -> serde_json::Value {
        let mut v = serde_json::to_value(self).unwrap_or_default();
        if let Some(m) = v.as_object_mut() {
            for k in self.inapplicable() {
                // A dotted key (`slip.stiffness`) is removed from its table.
                match k.split_once('.') {
                    Some((table, key)) => {
                        if let Some(t) = m.get_mut(table).and_then(|t| t.as_object_mut()) {
                            t.remove(key);
                        }
                    }
                    None => {
                        m.remove(k);
                    }
                }
            }
            m.insert("command".into(), serde_json::Value::String(Self::COMMAND.into()));
        }
        v
    }
}

/// The keys a user wrote, in the file and the overrides, as dotted paths (`gait.speed`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Given {
    pub keys: BTreeSet<String>,
}

impl Given {
    pub fn has(&self, key: &str) -> bool {
        self.keys.contains(key) || self.keys.iter().any(|k| k.starts_with(&format!("{key}.")))
    }

    /// Refuses the first of `keys` that was given: they do not apply to `what`.
    pub fn refuse(&self, keys: &[&str], what: &str) -> Result<()> {
        match keys.iter().find(|k| self.has(k)) {
            Some(k) => Err(ScenarioError::NotApplicable { key: k.to_string(), what: what.to_string() }),
            None => Ok(()),
        }
    }
}

/// One `key.path = value` override.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    pub key: String,
    pub value: toml::Value,
    /// What the user wrote, for messages.
    pub text: String,
}

impl Override {
    /// `key.path=value`, the value read as TOML (`0.8`, `true`, `"fpe"`, `[1, 2]`); a bare
    /// word is a string (`mode=stand`).
    pub fn parse(text: &str) -> Result<Override> {
        let bad = |reason: &str| ScenarioError::BadOverride { text: text.to_string(), reason: reason.to_string() };
        let (key, value) = text.split_once('=').ok_or_else(|| bad("expected key.path=value"))?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(|p| p.is_empty()) {
            return Err(bad("empty key"));
        }
        let value = value.trim();
        let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(value.to_string()));
        Ok(Override { key: key.to_string(), value: parsed, text: text.to_string() })
    }

    /// A shortcut flag's value as an override of `key`.
    pub fn of<T: Serialize>(key: &str, value: T) -> Override {
        let value = toml::Value::try_from(value).unwrap_or(toml::Value::String(String::new()));
        let text = format!("{key}={value}");
        Override { key: key.to_string(), value, text }
    }
}

/// Every key path of a table (`a`, `a.b` for nested tables' leaves).
fn key_paths(table: &toml::Table, prefix: &str, out: &mut BTreeSet<String>) {
    for (k, v) in table {
        let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(t) => key_paths(t, &path, out),
            _ => {
                out.insert(path);
            }
        }
    }
}

fn set_path(table: &mut toml::Table, path: &str, value: toml::Value) -> std::result::Result<(), String> {
    let mut parts: Vec<&str> = path.split('.').collect();
    let last = parts.pop().expect("a key");
    let mut t = table;
    for p in parts {
        let entry = t.entry(p.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry.as_table_mut().ok_or_else(|| format!("`{p}` is a value, not a table of keys"))?;
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// A command's settings from `text` (a file's contents, `source_name` its name in messages;
/// `None` for defaults only), then `overrides` applied in order, validated.
pub fn load<S: Settings>(text: Option<(&str, &str)>, overrides: &[Override]) -> Result<(S, Given)> {
    let mut given = Given::default();
    let mut settings = match text {
        None => S::default(),
        Some((text, source_name)) => {
            let parse = |e: toml::de::Error| ScenarioError::Parse {
                source_name: source_name.to_string(),
                message: e.to_string().trim_end().to_string(),
            };
            let table: toml::Table = toml::from_str(text).map_err(parse)?;
            if let Some(found) = table.get("command").and_then(|c| c.as_str())
                && found != S::COMMAND
            {
                return Err(ScenarioError::WrongCommand {
                    source_name: source_name.to_string(),
                    found: found.to_string(),
                    expected: S::COMMAND.to_string(),
                });
            }
            key_paths(&table, "", &mut given.keys);
            given.keys.remove("command");
            // Parsed from the text, not the table, so that errors carry the line; the
            // `command` line is blanked (the settings hold no command of their own).
            toml::from_str::<S>(&without_command(text)).map_err(parse)?
        }
    };
    if !overrides.is_empty() {
        let mut table = toml::Table::try_from(&settings).map_err(|e| ScenarioError::Invalid(format!("{}: {e}", S::COMMAND)))?;
        for o in overrides {
            set_path(&mut table, &o.key, o.value.clone()).map_err(|reason| ScenarioError::BadOverride { text: o.text.clone(), reason })?;
            given.keys.insert(o.key.clone());
        }
        settings = S::deserialize(table).map_err(|e: toml::de::Error| {
            // Name the override the message is about, when one key is named in it.
            let message = e.to_string().trim_end().to_string();
            let culprit = overrides.iter().rev().find(|o| message.contains(&format!("`{}`", o.key.rsplit('.').next().unwrap_or(&o.key))));
            match culprit {
                Some(o) => ScenarioError::BadOverride { text: o.text.clone(), reason: message },
                None => ScenarioError::Invalid(format!(
                    "{}: {message}",
                    overrides.iter().map(|o| o.text.as_str()).collect::<Vec<_>>().join(", ")
                )),
            }
        })?;
    }
    settings.validate(&given)?;
    Ok((settings, given))
}

/// `text` with its top-level `command = ...` line blanked, every other line where it was.
fn without_command(text: &str) -> String {
    let mut in_table = false;
    text.lines()
        .map(|line| {
            let t = line.trim_start();
            in_table |= t.starts_with('[');
            let key = t.split(['=', ' ', '\t']).next().unwrap_or("");
            if !in_table && key == "command" && t[key.len()..].trim_start().starts_with('=') { "" } else { line }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// [`load`] from a file.
pub fn load_file<S: Settings>(path: &Path, overrides: &[Override]) -> Result<(S, Given)> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io { file: name.clone(), message: e.to_string() })?;
    load(Some((&text, &name)), overrides)
}

/// The command a scenario file names with its `command` key.
pub fn command_of(text: &str, source_name: &str) -> Result<String> {
    let table: toml::Table =
        toml::from_str(text).map_err(|e| ScenarioError::Parse { source_name: source_name.to_string(), message: e.to_string() })?;
    match table.get("command") {
        Some(toml::Value::String(c)) => Ok(c.clone()),
        Some(other) => Err(ScenarioError::Parse {
            source_name: source_name.to_string(),
            message: format!("`command` must be a command's name, got {other}"),
        }),
        None => Err(ScenarioError::Parse {
            source_name: source_name.to_string(),
            message: format!("no `command` key: say which command runs it ({})", COMMANDS.join(", ")),
        }),
    }
}

/// The commands a scenario can run.
pub const COMMANDS: [&str; 9] = ["heel-drop", "drop", "slip", "fpe", "euler-pendulum", "push", "stand", "walk", "trajectory-walk"];

/// The settings as TOML, the form `--config` reads back.
pub fn to_toml<S: Serialize>(settings: &S) -> String {
    toml::to_string(settings).unwrap_or_default()
}

/// Calls `$f!(T)` with the settings type `T` of the command `$command` names.
macro_rules! for_command {
    ($command:expr, $source:expr, $f:ident) => {
        match $command {
            "heel-drop" => $f!(contact::HeelDrop),
            "drop" => $f!(contact::Drop),
            "slip" => $f!(reduced::Slip),
            "fpe" => $f!(balance::Fpe),
            "euler-pendulum" => $f!(balance::EulerPendulum),
            "push" => $f!(stepping::Push),
            "stand" => $f!(stepping::Stand),
            "walk" => $f!(walk::Walk),
            "trajectory-walk" => $f!(crate::control::trajectory::TrajectoryOptions),
            other => {
                return Err(ScenarioError::Parse {
                    source_name: $source.to_string(),
                    message: format!("unknown command `{other}` (expected one of {})", COMMANDS.join(", ")),
                })
            }
        }
    };
}

/// Runs any scenario (its text names the command) without output files: what a sweep does
/// for each point. Returns the effective settings and the summary, both as JSON.
pub fn run_text(text: &str, source_name: &str, overrides: &[Override]) -> Result<(serde_json::Value, serde_json::Value)> {
    let command = command_of(text, source_name)?;
    macro_rules! run {
        ($t:ty) => {{
            let (s, _) = load::<$t>(Some((text, source_name)), overrides)?;
            let summary = s.run().map_err(|e| ScenarioError::Invalid(describe(&e)))?;
            (s.echo(), summary)
        }};
    }
    Ok(for_command!(command.as_str(), source_name, run))
}

/// The effective settings of a scenario's text (its echo), checked, without running it;
/// and its command.
pub fn echo_text(text: &str, source_name: &str) -> Result<(serde_json::Value, String)> {
    let command = command_of(text, source_name)?;
    macro_rules! echo {
        ($t:ty) => {{ load::<$t>(Some((text, source_name)), &[])?.0.echo() }};
    }
    Ok((for_command!(command.as_str(), source_name, echo), command))
}

/// Checks a scenario's text (its command's keys, ranges and modes) without running it.
pub fn check_text(text: &str, source_name: &str) -> Result<String> {
    echo_text(text, source_name).map(|(_, command)| command)
}

/// An error and its causes, each told once: our errors already carry their source's text,
/// so a cause already in the message is left out.
pub fn describe(e: &anyhow::Error) -> String {
    let mut message = String::new();
    for cause in e.chain().map(|c| c.to_string()) {
        if !message.contains(&cause) {
            if !message.is_empty() {
                message.push_str(": ");
            }
            message.push_str(&cause);
        }
    }
    message
}

/// A scenario run to its summary (as JSON), with no observer and no output files.
pub trait Run {
    fn run(&self) -> anyhow::Result<serde_json::Value>;
}
