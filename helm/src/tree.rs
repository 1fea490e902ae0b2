//! The behaviour tree as a flat arena: nodes in a `Vec`, children as index ranges into a
//! second `Vec`, condition data (polygon vertices) in a third. Built once at load; ticking
//! and halting only read and write these vectors in place, so a tick allocates nothing.

use super::behaviours::{self, BehaviourState};
use super::events::EndStatus;
use super::{conditions, controls, decorators, HelmInputs, Shared, Status};
use seahelm_common::events::{Event, NodeId};
use seahelm_mission::plan::{Behaviour, Condition, NavSourceName, PlanKind, PlanNode};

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
    Depth {
        min_m: f64,
        max_m: f64,
    },
    Altitude {
        min_m: f64,
        max_m: f64,
    },
    /// Vertices `points[first..first + len]`.
    InsidePolygon {
        first: u32,
        len: u32,
    },
    DistanceFrom {
        point: [f64; 2],
        max_m: f64,
    },
    Elapsed {
        at_least_s: f64,
        less_than_s: f64,
    },
    /// Bit `NavSource as u8` set: accepted.
    NavSource {
        mask: u8,
    },
    GpsFixAge {
        max_s: f64,
    },
    /// Bit i set: effector i must be available.
    ActuatorsAvailable {
        mask: u16,
    },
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
    pub points: Vec<[f64; 2]>,
    pub behaviours: Vec<(Behaviour, BehaviourState)>,
}

/// What a tick reads and writes besides the tree itself.
pub(crate) struct Ctx<'a, 'b> {
    pub inp: &'a HelmInputs<'b>,
    pub sh: &'a mut Shared,
}

fn nav_bit(s: NavSourceName) -> u8 {
    1 << match s {
        NavSourceName::Ins => 0,
        NavSourceName::DeadReckoningDvl => 1,
        NavSourceName::DeadReckoningModel => 2,
        NavSourceName::Invalid => 3,
    }
}

impl Tree {
    /// Flattens a plan tree. Node ids are positions in `paths`, to which each node's path is
    /// appended.
    pub fn build(root: &PlanNode, paths: &mut Vec<String>) -> Tree {
        let mut t = Tree {
            nodes: Vec::new(),
            kids: Vec::new(),
            points: Vec::new(),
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
            PlanKind::Condition(c) => match c {
                Condition::Depth { min_m, max_m } => Kind::Depth {
                    min_m: *min_m,
                    max_m: *max_m,
                },
                Condition::Altitude { min_m, max_m } => Kind::Altitude {
                    min_m: *min_m,
                    max_m: *max_m,
                },
                Condition::InsidePolygon { points } => {
                    let first = self.points.len() as u32;
                    self.points.extend_from_slice(points);
                    Kind::InsidePolygon {
                        first,
                        len: points.len() as u32,
                    }
                }
                Condition::DistanceFrom { point, max_m } => Kind::DistanceFrom {
                    point: *point,
                    max_m: *max_m,
                },
                Condition::Elapsed {
                    at_least_s,
                    less_than_s,
                } => Kind::Elapsed {
                    at_least_s: *at_least_s,
                    less_than_s: *less_than_s,
                },
                Condition::NavSource { any_of } => Kind::NavSource {
                    mask: any_of.iter().fold(0, |m, s| m | nav_bit(*s)),
                },
                Condition::GpsFixAge { max_s } => Kind::GpsFixAge { max_s: *max_s },
                Condition::ActuatorsAvailable { indices } => Kind::ActuatorsAvailable {
                    mask: indices.iter().fold(0u16, |m, &i| m | (1u16 << (i & 15))),
                },
            },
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

    /// Ticks node `i`.
    pub fn tick(&mut self, i: usize, ctx: &mut Ctx) -> Status {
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
            Kind::Depth { min_m, max_m } => conditions::depth::check(ctx.inp, min_m, max_m),
            Kind::Altitude { min_m, max_m } => conditions::altitude::check(ctx.inp, min_m, max_m),
            Kind::InsidePolygon { first, len } => conditions::inside_polygon::check(
                ctx.inp,
                &self.points[first as usize..(first + len) as usize],
            ),
            Kind::DistanceFrom { point, max_m } => {
                conditions::distance_from::check(ctx.inp, point, max_m)
            }
            Kind::Elapsed {
                at_least_s,
                less_than_s,
            } => conditions::elapsed::check(ctx.inp, ctx.sh.t_start, at_least_s, less_than_s),
            Kind::NavSource { mask } => conditions::nav_source::check(ctx.inp, mask),
            Kind::GpsFixAge { max_s } => conditions::gps_fix_age::check(ctx.inp, max_s),
            Kind::ActuatorsAvailable { mask } => {
                conditions::actuators_available::check(ctx.inp, mask)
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
