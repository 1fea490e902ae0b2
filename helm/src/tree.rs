//! The behaviour tree as a flat arena: nodes in a `Vec`, children as index ranges into a
//! second `Vec`, the conditions' and the behaviours' parameters in their own. Built once at load; ticking
//! and halting only read and write these vectors in place, so a tick allocates nothing.

use super::behaviours::{self, BehaviourState};
use super::events::EndStatus;
use super::{conditions, controls, decorators, HelmInputs, Shared, Status};
use seahelm_common::events::{Event, NodeId};
use seahelm_mission::plan::{Behaviour, Condition, PlanKind, PlanNode};

/// What a node is, with its fixed parameters. `Copy`, so dispatch never borrows the arena.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Kind {
    Sequence,
    MemorySequence,
    Fallback,
    ReactiveSequence,
    ReactiveFallback,
    Parallel {
        success: u32,
        failure: u32,
    },
    Timeout {
        after_s: f64,
    },
    Retry {
        times: u32,
    },
    Repeat {
        times: u32,
    },
    Invert,
    ForceSuccess,
    ForceFailure,
    /// Index into [`Tree::conditions`].
    Condition(u32),
    /// Index into [`Tree::behaviours`].
    Behaviour(u32),
}

/// Per-node run state. `running` is false for an idle node.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct NodeState {
    pub running: bool,
    /// Control nodes: index of the child to tick; decorators: attempts or repetitions.
    pub cursor: u32,
    /// Decorators: start time of the current run, s.
    pub t0: f64,
    /// Set by a parallel parent on a child that has completed in the current run.
    pub done: Option<Status>,
}

#[derive(Debug, Clone)]
pub(crate) struct TNode {
    pub kind: Kind,
    pub first: u32,
    pub len: u32,
    pub state: NodeState,
    /// Global node id (index into the helm's path table).
    pub id: u32,
}

/// One tree (the mission, or the abort branch).
#[derive(Debug, Clone)]
pub(crate) struct Tree {
    pub nodes: Vec<TNode>,
    pub kids: Vec<u32>,
    /// The conditions' parameters, read in place by [`conditions::check`].
    pub conditions: Vec<Condition>,
    pub behaviours: Vec<(Behaviour, BehaviourState)>,
}

/// What a tick reads and writes besides the tree itself.
pub(crate) struct Ctx<'a, 'b> {
    pub inp: &'a HelmInputs<'b>,
    pub sh: &'a mut Shared,
}

impl Tree {
    /// Flattens a plan tree. Node ids are positions in `paths`, to which each node's path is
    /// appended.
    pub fn build(root: &PlanNode, paths: &mut Vec<String>) -> Tree {
        let mut t = Tree {
            nodes: Vec::new(),
            kids: Vec::new(),
            conditions: Vec::new(),
            behaviours: Vec::new(),
        };
        // Breadth-first so that each node's children are contiguous in `kids`.
        let mut queue: std::collections::VecDeque<(&PlanNode, usize)> = Default::default();
        let root_i = t.push(root, paths);
        queue.push_back((root, root_i));
        while let Some((pn, i)) = queue.pop_front() {
            let first = t.kids.len() as u32;
            for c in &pn.children {
                let ci = t.push(c, paths);
                t.kids.push(ci as u32);
                queue.push_back((c, ci));
            }
            t.nodes[i].first = first;
            t.nodes[i].len = pn.children.len() as u32;
        }
        t
    }

    fn push(&mut self, pn: &PlanNode, paths: &mut Vec<String>) -> usize {
        let kind = match &pn.kind {
            PlanKind::Sequence => Kind::Sequence,
            PlanKind::MemorySequence => Kind::MemorySequence,
            PlanKind::Fallback => Kind::Fallback,
            PlanKind::ReactiveSequence => Kind::ReactiveSequence,
            PlanKind::ReactiveFallback => Kind::ReactiveFallback,
            PlanKind::Parallel {
                success_threshold,
                failure_threshold,
            } => Kind::Parallel {
                success: *success_threshold,
                failure: *failure_threshold,
            },
            PlanKind::Timeout { after_s } => Kind::Timeout { after_s: *after_s },
            PlanKind::Retry { times } => Kind::Retry { times: *times },
            PlanKind::Repeat { times } => Kind::Repeat { times: *times },
            PlanKind::Invert => Kind::Invert,
            PlanKind::ForceSuccess => Kind::ForceSuccess,
            PlanKind::ForceFailure => Kind::ForceFailure,
            PlanKind::Condition(c) => {
                self.conditions.push(c.clone());
                Kind::Condition(self.conditions.len() as u32 - 1)
            }
            PlanKind::Behaviour(b) => {
                self.behaviours.push((b.clone(), BehaviourState::default()));
                Kind::Behaviour(self.behaviours.len() as u32 - 1)
            }
        };
        let id = paths.len() as u32;
        paths.push(pn.path.clone());
        self.nodes.push(TNode {
            kind,
            first: 0,
            len: 0,
            state: NodeState::default(),
            id,
        });
        self.nodes.len() - 1
    }

    pub fn child(&self, i: usize, k: u32) -> usize {
        self.kids[(self.nodes[i].first + k) as usize] as usize
    }

    /// Ticks node `i`. A failure that no node below `i` began on this tick began at `i`
    /// (a failed condition or behaviour, an `invert` whose child succeeded, an expired
    /// `timeout`): it is kept in [`Shared::failed`] for the `mission_failed` event.
    pub fn tick(&mut self, i: usize, ctx: &mut Ctx) -> Status {
        let before = ctx.sh.failures;
        let s = self.step(i, ctx);
        if s == Status::Failure && ctx.sh.failures == before {
            ctx.sh.failures = before.wrapping_add(1);
            ctx.sh.failed = NodeId(self.nodes[i].id);
        }
        s
    }

    fn step(&mut self, i: usize, ctx: &mut Ctx) -> Status {
        match self.nodes[i].kind {
            Kind::Sequence => controls::sequence::tick(self, i, ctx),
            Kind::MemorySequence => controls::memory_sequence::tick(self, i, ctx),
            Kind::Fallback => controls::fallback::tick(self, i, ctx),
            Kind::ReactiveSequence => controls::reactive_sequence::tick(self, i, ctx),
            Kind::ReactiveFallback => controls::reactive_fallback::tick(self, i, ctx),
            Kind::Parallel { success, failure } => {
                controls::parallel::tick(self, i, ctx, success, failure)
            }
            Kind::Timeout { after_s } => decorators::timeout::tick(self, i, ctx, after_s),
            Kind::Retry { times } => decorators::retry::tick(self, i, ctx, times),
            Kind::Repeat { times } => decorators::repeat::tick(self, i, ctx, times),
            Kind::Invert => decorators::invert::tick(self, i, ctx),
            Kind::ForceSuccess => decorators::force_success::tick(self, i, ctx),
            Kind::ForceFailure => decorators::force_failure::tick(self, i, ctx),
            Kind::Condition(c) => {
                conditions::check(&self.conditions[c as usize], ctx.inp, ctx.sh.t_start)
            }
            Kind::Behaviour(b) => {
                let id = self.nodes[i].id;
                let (spec, st) = &mut self.behaviours[b as usize];
                let s = behaviours::tick(spec, st, id, ctx);
                self.nodes[i].state.running = s == Status::Running;
                s
            }
        }
    }

    /// Halts node `i` if it is running: its running descendants first, then its own state.
    /// Halting an idle node does nothing.
    pub fn halt(&mut self, i: usize, ctx: &mut Ctx) {
        if let Kind::Behaviour(b) = self.nodes[i].kind {
            let id = self.nodes[i].id;
            let (_, st) = &mut self.behaviours[b as usize];
            if st.running {
                behaviours::end(st, id, EndStatus::Halted, ctx);
            }
        } else if self.nodes[i].state.running {
            for k in 0..self.nodes[i].len {
                let c = self.child(i, k);
                self.halt(c, ctx);
            }
        }
        let keep = match self.nodes[i].kind {
            // Keeps its place across a halt; only completing resets it.
            Kind::MemorySequence => self.nodes[i].state.cursor,
            _ => 0,
        };
        self.nodes[i].state = NodeState {
            cursor: keep,
            ..NodeState::default()
        };
    }

    /// Forgets everything about node `i` (which must not be running), including the place
    /// of a memory sequence.
    pub fn reset(&mut self, i: usize) {
        self.nodes[i].state = NodeState::default();
    }

    /// Halts the children `from..len` of node `i`.
    pub fn halt_children_from(&mut self, i: usize, from: u32, ctx: &mut Ctx) {
        for k in from..self.nodes[i].len {
            let c = self.child(i, k);
            self.halt(c, ctx);
        }
    }

    pub fn state(&mut self, i: usize) -> &mut NodeState {
        &mut self.nodes[i].state
    }

    pub fn len_children(&self, i: usize) -> u32 {
        self.nodes[i].len
    }

    /// Logs an event about node `i`, made from its id.
    pub fn event(&self, i: usize, ctx: &mut Ctx, event: impl FnOnce(NodeId) -> Event) {
        ctx.sh
            .logs
            .event(ctx.inp.t, event(NodeId(self.nodes[i].id)));
    }
}
