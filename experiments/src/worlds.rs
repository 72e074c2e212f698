//! The worlds of the planning experiments (Sec. VI-B): one per scene condition and landmark set,
//! each with the map variants built over its own field region. Loaded, and their maps built, on
//! first use: a shard or a resumed run that needs one world does not build the others.

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use crate::harness::{HarnessError, Result};
use crate::layout::Layout;
use crate::planning::{
    MapBuildSpec, MapVariant, PlanningMap, PlanningWorld, build_planning_maps, condition,
};

/// Where a planning experiment's landmarks come from (shared by `rrt` and `trajopt`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSource {
    /// Seed of the warehouse (`Scene::warehouse_with`).
    pub scene_seed: u64,
    /// Scene conditions to run (`dense`, `paper-like`); each needs its settings table.
    pub conditions: Vec<String>,
    /// Landmark sets exported by `map_warehouse` (`r2-a20`, `r1-a30`), per condition.
    pub landmark_sets: Vec<String>,
    /// Use a [`PlanningWorld::stand_in`] set when a landmark file is missing (announced in
    /// stdout and recorded per row); otherwise a missing file is an error.
    pub allow_stand_in: bool,
    /// Landmarks of the stand-in set.
    pub stand_in_landmarks: usize,
    /// Seed of the stand-in set.
    pub stand_in_seed: u64,
}

impl WorldSource {
    /// Checks the names (conditions must have settings in `settings`).
    pub fn check<T>(&self, settings: &BTreeMap<String, T>) -> Result<()> {
        let bad = |why: String| Err(HarnessError::Experiment(why));
        if self.conditions.is_empty() || self.landmark_sets.is_empty() {
            return bad("conditions and landmark_sets must not be empty".into());
        }
        for c in &self.conditions {
            condition(c).map_err(HarnessError::Experiment)?;
            if !settings.contains_key(c) {
                return bad(format!("condition '{c}' has no [condition.{c}] table"));
            }
        }
        Ok(())
    }
}

/// A world with its built maps.
pub struct WorldMaps {
    /// The scene and landmarks.
    pub world: PlanningWorld,
    /// One map per variant, in the config's order.
    pub maps: Vec<PlanningMap>,
}

impl WorldMaps {
    /// The map of `variant`.
    pub fn map(&self, variant: &MapVariant) -> Result<&PlanningMap> {
        self.maps
            .iter()
            .find(|m| &m.variant == variant)
            .ok_or_else(|| HarnessError::Experiment(format!("no map {}", variant.label())))
    }
}

type Slot = OnceLock<std::result::Result<Arc<WorldMaps>, String>>;

/// The worlds of a config, each made on first use (thread-safe: a second case waiting for the
/// same world blocks until the first has built it).
pub struct Worlds {
    source: WorldSource,
    layout: Layout,
    variants: Vec<MapVariant>,
    specs: BTreeMap<String, MapBuildSpec>,
    slots: BTreeMap<(String, String), Slot>,
}

impl Worlds {
    /// The worlds of `source` with `variants`, built with `specs[condition]`, landmark files
    /// from `layout`.
    pub fn new(
        source: &WorldSource,
        layout: &Layout,
        variants: Vec<MapVariant>,
        specs: BTreeMap<String, MapBuildSpec>,
    ) -> Self {
        let mut slots = BTreeMap::new();
        for c in &source.conditions {
            for l in &source.landmark_sets {
                slots.insert((c.clone(), l.clone()), OnceLock::new());
            }
        }
        Self {
            source: source.clone(),
            layout: layout.clone(),
            variants,
            specs,
            slots,
        }
    }

    /// The world of `(condition, landmarks)` with its maps.
    pub fn get(&self, cond: &str, landmarks: &str) -> Result<Arc<WorldMaps>> {
        let slot = self
            .slots
            .get(&(cond.to_string(), landmarks.to_string()))
            .ok_or_else(|| HarnessError::Experiment(format!("no world {cond} / {landmarks}")))?;
        slot.get_or_init(|| self.make(cond, landmarks))
            .clone()
            .map_err(HarnessError::Experiment)
    }

    /// The world of `(condition, landmarks)` if its maps were built already (None otherwise:
    /// nothing is built).
    pub fn built(&self, cond: &str, landmarks: &str) -> Option<Arc<WorldMaps>> {
        self.slots
            .get(&(cond.to_string(), landmarks.to_string()))?
            .get()?
            .clone()
            .ok()
    }

    /// The world of `(condition, landmarks)` without its maps: the landmark set (or the stand-in
    /// set the source allows), with its tracks when `map_warehouse` exported them.
    pub fn world(&self, cond: &str, landmarks: &str) -> std::result::Result<PlanningWorld, String> {
        let s = &self.source;
        let world = PlanningWorld::load_or_stand_in(
            condition(cond)?,
            s.scene_seed,
            &self.layout.landmark_set(cond, landmarks),
            landmarks,
            s.allow_stand_in
                .then_some((s.stand_in_landmarks, s.stand_in_seed)),
        )?;
        let (tracks, views) = (
            self.layout.landmark_tracks(cond, landmarks),
            self.layout.mapping_views(cond),
        );
        let world = if !world.stand_in && tracks.exists() && views.exists() {
            world.with_tracks(&tracks, &views)?
        } else {
            world
        };
        Ok(world)
    }

    fn make(&self, cond: &str, landmarks: &str) -> std::result::Result<Arc<WorldMaps>, String> {
        let world = self.world(cond, landmarks)?;
        let spec = MapBuildSpec {
            cache_dir: Some(self.layout.cache("fields")),
            ..self
                .specs
                .get(cond)
                .ok_or_else(|| format!("no build spec for condition '{cond}'"))?
                .clone()
        };
        let maps = build_planning_maps(&world, &self.variants, &spec, &|m| {
            println!("[{cond} / {landmarks}] {m}")
        })?;
        Ok(Arc::new(WorldMaps { world, maps }))
    }
}

/// The settings of `condition` in a config's `[condition.<name>]` tables.
pub fn settings_of<'a, T>(table: &'a BTreeMap<String, T>, condition: &str) -> Result<&'a T> {
    table
        .get(condition)
        .ok_or_else(|| HarnessError::Experiment(format!("no [condition.{condition}]")))
}

/// `build` over the field region `[min, max]` of a condition.
pub fn build_in(build: &MapBuildSpec, min: [f64; 3], max: [f64; 3]) -> MapBuildSpec {
    MapBuildSpec {
        region_min: min,
        region_max: max,
        ..build.clone()
    }
}

/// The runs of a planning experiment, in the fixed case order condition, configuration,
/// landmark set, map, seed: `configs(condition)` names the configurations of a condition,
/// `seeds` the repetitions (`[None]` for a deterministic planner).
pub fn run_keys(
    experiment: &str,
    source: &WorldSource,
    maps: &[String],
    configs: &dyn Fn(&str) -> Result<Vec<String>>,
    seeds: &dyn Fn(&str) -> Result<Vec<Option<u64>>>,
) -> Result<Vec<crate::layout::RunKey>> {
    let maps = MapVariant::parse_all(maps).map_err(HarnessError::Experiment)?;
    let mut keys = Vec::new();
    for cond in &source.conditions {
        let seeds = seeds(cond)?;
        for config in configs(cond)? {
            for lm in &source.landmark_sets {
                for map in &maps {
                    for &seed in &seeds {
                        keys.push(crate::layout::RunKey {
                            experiment: experiment.into(),
                            condition: cond.clone(),
                            config: config.clone(),
                            landmarks: lm.clone(),
                            map: *map,
                            seed,
                        });
                    }
                }
            }
        }
    }
    Ok(keys)
}
