//! Commands from a script (a deck table or a recording) in place of a live guidance node.

use super::{Command, GuidanceLink, GuidanceQuery, LinkAnswer, LinkError};

/// Answers each query with the scripted command of the same sequence number, or a hold
/// command when the script has none for it. Used by offline decks and `mats rerun`.
#[derive(Debug, Clone, Default)]
pub struct ScriptedGuidance {
    commands: Vec<Command>,
    next: usize,
}

impl ScriptedGuidance {
    /// A script of commands; they are sorted by sequence number.
    pub fn new(mut commands: Vec<Command>) -> Self {
        commands.sort_by_key(|c| c.sequence);
        ScriptedGuidance { commands, next: 0 }
    }
}

impl GuidanceLink for ScriptedGuidance {
    fn exchange(&mut self, query: &GuidanceQuery, _timeout_s: f64) -> Result<LinkAnswer, LinkError> {
        while self.next < self.commands.len() && self.commands[self.next].sequence < query.sequence {
            self.next += 1;
        }
        match self.commands.get(self.next) {
            Some(c) if c.sequence == query.sequence => {
                self.next += 1;
                Ok(LinkAnswer::Command(c.clone()))
            }
            _ => Ok(LinkAnswer::Command(Command::hold(query.sequence))),
        }
    }
}
