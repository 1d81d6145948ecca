//! A structure-aware fuzzer of the case schema and set-up (issue 29, item 3).
//!
//! Inputs are built from the shipped cases (every table: flume, piston, gate, periodic box,
//! initial field, probes, control volume, mixing), made small, then edited through the
//! schema: real keys set to random, extreme and wrong-typed values, real keys added where
//! a case lacks them (with values other cases or docs/CASES.md use), keys and tables
//! removed, misspelt keys inserted, and `--set` overrides of real keys. The fuzzer writes
//! the TOML itself, so it knows the line of every key. Each outcome is asserted:
//! - an error names a key: an `Invalid` error's key is a real key or table of the schema,
//!   and where that key is written in the text the error carries its line; a schema error
//!   (unknown field, wrong type) names the key in backquotes, with the line when the
//!   offending key came from the text;
//! - or the set-up either fails with such an error or builds a world that runs 20 steps
//!   with finite fields, or stops with a solver error that names the particle (or the
//!   time step that collapsed, or the guard's removal count).
//!
//! The fast suite runs 3,000 inputs (2,000 covered every table until the 3D tank became a
//! fourteenth base and thinned the wet beds' mixing table out of the runs); `scripts/validate
//! fuzz` runs 10^5 with a fresh seed
//! (`FUZZ_INPUTS`, `FUZZ_SEED`; a failure prints the seed and the input to replay it).

use rayon::prelude::*;
use sphi_core::case::{Case, CaseError};
use sphi_core::time::SolverError;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;
use toml::{Table, Value};

/// Fluid particles of a base case after it is made small.
const SMALL: usize = 1500;
/// The largest world the fuzzer steps (a mutation can refine the spacing).
const MAX_STEPPED: usize = 6000;
const STEPS: usize = 20;

// ---------------------------------------------------------------- random numbers

/// SplitMix64: a fixed stream per input, so input k replays alone.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}

// ---------------------------------------------------------------- the schema

/// Every key path (array indices dropped: `fluid.max`, `wall.motion.period`) with the
/// values the shipped cases, the named schemes and docs/CASES.md give it; the tables.
struct Schema {
    keys: BTreeMap<String, Vec<Value>>,
    tables: BTreeSet<String>,
    arrays: BTreeSet<String>,
}

fn repo(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path)
}

fn walk(prefix: &str, t: &Table, s: &mut Schema) {
    for (k, v) in t {
        let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            Value::Table(sub) => {
                s.tables.insert(path.clone());
                walk(&path, sub, s);
            }
            Value::Array(a) if !a.is_empty() && a.iter().all(Value::is_table) => {
                s.arrays.insert(path.clone());
                for e in a {
                    walk(&path, e.as_table().unwrap(), s);
                }
            }
            _ => s.keys.entry(path).or_default().push(v.clone()),
        }
    }
}

/// Keys and quoted values from the key tables of docs/CASES.md (`| `key` | default | …`):
/// the optional keys no shipped case sets (`physics.mach`, `time.dt`, …).
fn doc_keys(s: &mut Schema) {
    let md = std::fs::read_to_string(repo("docs/CASES.md")).expect("docs/CASES.md");
    for line in md.lines().filter(|l| l.starts_with("| `")) {
        let cols: Vec<&str> = line.split('|').collect();
        let ticks = |c: &str| c.split('`').skip(1).step_by(2).map(str::to_string).collect::<Vec<_>>();
        let mut prefix = String::new();
        let mut last_table = String::new();
        let mut found = vec![];
        for tok in ticks(cols[1]) {
            let tok = tok.trim().to_string();
            if let Some(t) = tok.strip_prefix("[[").and_then(|t| t.strip_suffix("]]")) {
                prefix = t.to_string();
                continue;
            }
            let full = if let Some(rest) = tok.strip_prefix('.') {
                format!("{last_table}.{rest}")
            } else if !prefix.is_empty() {
                format!("{prefix}.{tok}")
            } else {
                tok.clone()
            };
            // `motion.period` is a sub-table of a wall
            let full = match s.tables.iter().find(|t| t.ends_with(&format!(".{}", full.split('.').next().unwrap_or("")))) {
                Some(t) if !s.tables.contains(full.split('.').next().unwrap_or("")) && !s.arrays.contains(full.split('.').next().unwrap_or("")) => {
                    format!("{}.{}", t.rsplit_once('.').unwrap().0, full)
                }
                _ => full,
            };
            let head = full.split('.').next().unwrap_or("").to_string();
            if !(s.tables.contains(&head) || s.arrays.contains(&head)) || !full.contains('.') {
                continue;
            }
            last_table = full.rsplit_once('.').map(|(a, _)| a.to_string()).unwrap_or_default();
            found.push(full);
        }
        let quoted: Vec<Value> = cols[2..]
            .iter()
            .flat_map(|c| c.split('"').skip(1).step_by(2).map(str::to_string).collect::<Vec<_>>())
            .filter(|q| !q.is_empty() && q.len() < 30 && !q.contains(' '))
            .map(Value::String)
            .collect();
        for k in found {
            // a documented key's sub-table (`wall.stl` of `wall.stl.file`) is a table of the
            // schema even where no shipped case writes it
            if let Some((parent, _)) = k.rsplit_once('.') {
                if parent.contains('.') {
                    s.tables.insert(parent.to_string());
                }
            }
            let e = s.keys.entry(k).or_default();
            e.extend(quoted.iter().cloned());
        }
    }
}

fn base_names() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(repo("cases"))
        .expect("cases/")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    v.sort();
    v
}

/// The shipped cases, each made small (its spacing coarsened by a whole factor until it
/// holds at most `SMALL` fluid particles; the largest factor that still validates), and
/// the schema they span.
struct Corpus {
    bases: Vec<(String, Table)>,
    /// the shipped cases no coarsening makes small
    left_out: Vec<(String, Table)>,
    schema: Schema,
}

fn corpus() -> &'static Corpus {
    static C: OnceLock<Corpus> = OnceLock::new();
    C.get_or_init(|| {
        let mut schema = Schema { keys: BTreeMap::new(), tables: BTreeSet::new(), arrays: BTreeSet::new() };
        let mut bases = vec![];
        let mut left_out = vec![];
        for name in base_names() {
            let text = std::fs::read_to_string(repo(&format!("cases/{name}"))).unwrap();
            let tree: Table = text.parse().unwrap_or_else(|e| panic!("cases/{name}: {e}"));
            walk("", &tree, &mut schema);
            // the defaults too: a parsed case written back has every key it has a value for
            let case = Case::from_toml_str(&text, &[]).unwrap_or_else(|e| panic!("cases/{name}: {e}"));
            walk("", &case.to_toml().parse::<Table>().unwrap(), &mut schema);
            match small(&tree) {
                Some(t) => bases.push((name.clone(), t)),
                None => left_out.push((name.clone(), tree)),
            }
        }
        for sch in sphi_core::case::schemes::SCHEMES {
            schema.keys.entry("sph.scheme".into()).or_default().push(Value::String(sch.name.into()));
            for (k, v) in sch.keys {
                let v: Table = format!("v = {v}").parse().unwrap();
                schema.keys.entry(k.to_string()).or_default().push(v["v"].clone());
            }
        }
        doc_keys(&mut schema);
        for v in schema.keys.values_mut() {
            v.dedup();
        }
        Corpus { bases, left_out, schema }
    })
}

fn spacing(t: &Table) -> f64 {
    t["particles"]["spacing"].as_float().unwrap()
}

/// Fluid particles of a case, estimated from its blocks' areas (volumes in 3D; an upper
/// bound: a flume's water is trimmed by its bed), without building it.
fn fluid_estimate(case: &Case) -> f64 {
    let dx = case.particles.spacing;
    let (_, fluid) = case.walls_and_fluid();
    let d = case.dim.min(3);
    fluid.iter().map(|f| (0..d).map(|a| (f.max.get(a).unwrap_or(&0.0) - f.min.get(a).unwrap_or(&0.0)).abs()).product::<f64>()).sum::<f64>() / dx.powi(d as i32)
}

/// Boundary particles of a case's walls per layer, estimated without building it: a
/// polyline's length / Δx, a box's surface / Δx^{dim−1}, a plane's largest cross-section of
/// the domain / Δx^{dim−1}.
fn wall_estimate(case: &Case) -> f64 {
    let dx = case.particles.spacing;
    let (walls, _) = case.walls_and_fluid();
    let d = case.dim.min(3);
    walls
        .iter()
        .map(|w| match &w.shape_box {
            Some(b) => {
                let side = |a: usize| (b.max.get(a).unwrap_or(&0.0) - b.min.get(a).unwrap_or(&0.0)).abs() + 2.0 * dx;
                let faces: f64 = (0..d).map(|a| 2.0 * (0..d).filter(|&c| c != a).map(side).product::<f64>()).sum();
                faces / dx.powi(d as i32 - 1)
            }
            // a plane is clipped to the domain box: at most its largest cross-section
            None if w.plane.is_some() => {
                let side = |a: usize| (case.domain.max.get(a).unwrap_or(&0.0) - case.domain.min.get(a).unwrap_or(&0.0)).abs() + 2.0 * dx;
                let sides: Vec<f64> = (0..d).map(side).collect();
                sides.iter().product::<f64>() / sides.iter().cloned().fold(f64::INFINITY, f64::min) / dx.powi(d as i32 - 1)
            }
            None => w.points.windows(2).map(|s| (s[1][0] - s[0][0]).hypot(s[1][1] - s[0][1])).sum::<f64>() / dx,
        })
        .sum()
}

/// The base made small: spacing × f (wall layers ÷ f) for the smallest whole f that gives at most `SMALL`
/// fluid particles (estimated) and still validates and builds; None if there is none (the 5-mm wet
/// bed is thinner than any coarser spacing).
fn small(t: &Table) -> Option<Table> {
    let dx = spacing(&t);
    for f in 1..=12 {
        let mut c = t.clone();
        c["particles"].as_table_mut().unwrap().insert("spacing".into(), Value::Float(dx * f as f64));
        // walls keep their thickness (a gate's layers fit between its faces)
        if let Some(Value::Array(walls)) = c.get_mut("wall") {
            for w in walls.iter_mut().filter_map(Value::as_table_mut) {
                if let Some(l) = w.get("layers").and_then(Value::as_integer) {
                    w.insert("layers".into(), Value::Integer((l / f as i64).max(1)));
                }
            }
        }
        let Ok(case) = Case::from_toml_str(&toml::to_string(&c).unwrap(), &[]) else { continue };
        // (the set-up checks what depends on the built lattice, e.g. a gate's thickness)
        if fluid_estimate(&case) <= SMALL as f64 {
            let built = match case.dim {
                3 => sphi_core::setup::build::<3>(&case).map(|_| ()),
                _ => sphi_core::setup::build::<2>(&case).map(|_| ()),
            };
            match built {
                Ok(()) => return Some(c),
                Err(e) => eprintln!("spacing {}: {e}", dx * f as f64),
            }
        }
    }
    None
}

// ---------------------------------------------------------------- mutations

/// Where a key lives in a tree: `fluid.1.max` addresses the second fluid block.
fn get_mut<'a>(t: &'a mut Table, path: &[String]) -> Option<&'a mut Value> {
    let (first, rest) = path.split_first()?;
    let v = t.get_mut(first)?;
    if rest.is_empty() {
        return Some(v);
    }
    match v {
        Value::Table(sub) => get_mut(sub, rest),
        Value::Array(a) => {
            let i: usize = rest[0].parse().ok()?;
            let e = a.get_mut(i)?;
            if rest.len() == 1 {
                return Some(e);
            }
            get_mut(e.as_table_mut()?, &rest[1..])
        }
        _ => None,
    }
}

/// Every leaf of a tree as (addressable path, normalized path).
fn leaves(prefix: &str, norm: &str, t: &Table, out: &mut Vec<(String, String)>) {
    for (k, v) in t {
        let p = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        let n = if norm.is_empty() { k.clone() } else { format!("{norm}.{k}") };
        match v {
            Value::Table(sub) => leaves(&p, &n, sub, out),
            Value::Array(a) if !a.is_empty() && a.iter().all(Value::is_table) => {
                for (i, e) in a.iter().enumerate() {
                    leaves(&format!("{p}.{i}"), &n, e.as_table().unwrap(), out);
                }
            }
            _ => out.push((p, n)),
        }
    }
}

/// An override's address as errors write it: `probe.0.at` → `probe[0].at`.
fn indexed(addr: &str) -> String {
    let mut out = String::new();
    for part in addr.trim().split('.') {
        if part.parse::<usize>().is_ok() {
            out.push_str(&format!("[{part}]"));
        } else {
            if !out.is_empty() {
                out.push('.');
            }
            out.push_str(part);
        }
    }
    out
}

fn normalize(path: &str) -> String {
    // `fluid[1].max` (errors) and `fluid.1.max` (overrides) → `fluid.max`
    let mut out = String::new();
    let mut skip = false;
    for c in path.chars() {
        match c {
            '[' => skip = true,
            ']' => skip = false,
            _ if !skip => out.push(c),
            _ => {}
        }
    }
    out.split('.').filter(|p| p.parse::<usize>().is_err()).collect::<Vec<_>>().join(".")
}

fn random_number(r: &mut Rng, near: Option<f64>) -> Value {
    match r.below(12) {
        0 => Value::Float(0.0),
        1 => Value::Float(-1.0),
        2 => Value::Float(f64::NAN),
        3 => Value::Float(if r.chance(0.5) { f64::INFINITY } else { f64::NEG_INFINITY }),
        4 => Value::Float(if r.chance(0.5) { 1e308 } else { 1e-300 }),
        5 => Value::Integer(r.below(100) as i64),
        6 => Value::Integer(i64::MAX),
        7 => Value::Float(-0.0),
        // near the case's own value: the changes that make valid cases
        _ => match near {
            Some(x) if x != 0.0 => Value::Float(x * (0.25 + 1.75 * r.unit()) * if r.chance(0.1) { -1.0 } else { 1.0 }),
            _ => Value::Float((r.unit() * 8.0 - 4.0).exp2() * if r.chance(0.3) { -1.0 } else { 1.0 }),
        },
    }
}

fn wrong_type(r: &mut Rng) -> Value {
    match r.below(5) {
        0 => Value::String("x".into()),
        1 => Value::Boolean(r.chance(0.5)),
        2 => Value::Array(vec![]),
        3 => Value::Array(vec![Value::String("a".into()), Value::Integer(1)]),
        _ => Value::String(String::new()),
    }
}

/// A value for a key: one the schema knows for it, the current one perturbed, an extreme
/// number, a wrong type, or an array of the wrong length.
fn value_for(r: &mut Rng, schema: &Schema, norm: &str, current: Option<&Value>) -> Value {
    let all = schema.keys.get(norm).map(Vec::as_slice).unwrap_or(&[]);
    // a point of a 2D case takes the 2D cases' points, of a 3D case the 3D ones' (a point
    // of the other dimension is what the perturbations below try)
    let same_len: Vec<Value> = match current {
        Some(Value::Array(a)) => all.iter().filter(|v| v.as_array().is_some_and(|b| b.len() == a.len())).cloned().collect(),
        _ => vec![],
    };
    let pool = if same_len.is_empty() { all } else { same_len.as_slice() };
    let like = current.or(pool.first());
    match r.below(10) {
        0..=2 if !pool.is_empty() => r.pick(pool).clone(),
        3 => wrong_type(r),
        _ => match like {
            Some(Value::Float(x)) => random_number(r, Some(*x)),
            Some(Value::Integer(i)) => {
                if r.chance(0.5) {
                    Value::Integer(i.saturating_add(r.below(5) as i64 - 2))
                } else {
                    random_number(r, Some(*i as f64))
                }
            }
            Some(Value::Boolean(b)) => Value::Boolean(if r.chance(0.8) { !b } else { *b }),
            Some(Value::String(s)) => match r.below(3) {
                0 => Value::String(format!("{s}x")),
                1 => Value::String(s.to_uppercase()),
                _ => Value::String(s.chars().rev().collect()),
            },
            Some(Value::Array(a)) => {
                let mut a = a.clone();
                match r.below(4) {
                    0 if !a.is_empty() => {
                        a.pop();
                    }
                    1 => a.push(random_number(r, None)),
                    _ if !a.is_empty() => {
                        let k = r.below(a.len());
                        let near = a[k].as_float().or(a[k].as_integer().map(|i| i as f64));
                        a[k] = if a[k].is_array() { wrong_type(r) } else { random_number(r, near) };
                    }
                    _ => {}
                }
                Value::Array(a)
            }
            _ => random_number(r, None),
        },
    }
}

/// One fuzzer input: the case text it wrote, the overrides, and what it changed.
#[derive(Debug)]
struct Input {
    base: String,
    text: String,
    overrides: Vec<String>,
    /// normalized keys it changed (for the coverage count)
    touched: Vec<String>,
    /// line of every key and table header in `text` (`fluid[1].max`, 1-based)
    lines: BTreeMap<String, Vec<usize>>,
}

fn mutate(r: &mut Rng) -> Input {
    let c = corpus();
    let (base, tree) = r.pick(&c.bases);
    let mut tree = tree.clone();
    let mut overrides = vec![];
    let mut touched = vec![];
    for _ in 0..1 + r.below(3) {
        let mut ls = vec![];
        leaves("", "", &tree, &mut ls);
        match r.below(10) {
            // set a key the case has
            0..=3 if !ls.is_empty() => {
                let (p, n) = r.pick(&ls).clone();
                let parts: Vec<String> = p.split('.').map(str::to_string).collect();
                let cur = get_mut(&mut tree, &parts).map(|v| v.clone());
                let v = value_for(r, &c.schema, &n, cur.as_ref());
                *get_mut(&mut tree, &parts).unwrap() = v;
                touched.push(n);
            }
            // add a real key the case may lack (or set it)
            4 | 5 => {
                let keys: Vec<&String> = c.schema.keys.keys().collect();
                let n = r.pick(&keys).to_string();
                let v = value_for(r, &c.schema, &n, None);
                insert(&mut tree, &n, v, r);
                touched.push(n);
            }
            // remove a key, a table or an entry of an array of tables
            6 => {
                if r.chance(0.7) && !ls.is_empty() {
                    let (p, n) = r.pick(&ls).clone();
                    remove(&mut tree, &p);
                    touched.push(n);
                } else {
                    let names: Vec<String> = tree.keys().cloned().collect();
                    let k = r.pick(&names).clone();
                    if let Some(Value::Array(a)) = tree.get_mut(&k) {
                        if !a.is_empty() {
                            let i = r.below(a.len());
                            a.remove(i);
                        }
                    } else {
                        tree.remove(&k);
                    }
                    touched.push(k);
                }
            }
            // a misspelt key in a real table
            7 if !ls.is_empty() => {
                let (p, n) = r.pick(&ls).clone();
                let bad = format!("{p}{}", r.pick(&["s", "_", "x", "2"]));
                let parts: Vec<String> = bad.split('.').map(str::to_string).collect();
                if let Some((last, head)) = parts.split_last() {
                    let parent = if head.is_empty() { Some(&mut tree) } else { get_mut(&mut tree, head).and_then(Value::as_table_mut) };
                    if let Some(t) = parent {
                        t.insert(last.clone(), Value::Integer(1));
                    }
                }
                touched.push(n);
            }
            // a `--set` override of a real key (as a user types it)
            _ => {
                let (addr, n) = if r.chance(0.6) && !ls.is_empty() {
                    r.pick(&ls).clone()
                } else {
                    let keys: Vec<&String> = c.schema.keys.keys().collect();
                    let n = r.pick(&keys).to_string();
                    (n.clone(), n)
                };
                let v = value_for(r, &c.schema, &n, None);
                overrides.push(format!("{addr}={}", inline(&v)));
                touched.push(n);
            }
        }
    }
    let (text, lines) = write(&tree);
    Input { base: base.clone(), text, overrides, touched, lines }
}

/// Insert a normalized key into a tree: into an existing array entry (a random one) or
/// table, creating tables on the way.
fn insert(t: &mut Table, norm: &str, v: Value, r: &mut Rng) {
    let (head, rest) = match norm.split_once('.') {
        Some((h, rest)) => (h, Some(rest)),
        None => (norm, None),
    };
    let Some(rest) = rest else {
        t.insert(head.into(), v);
        return;
    };
    let e = t.entry(head.to_string()).or_insert_with(|| Value::Table(Table::new()));
    match e {
        Value::Table(sub) => insert(sub, rest, v, r),
        Value::Array(a) if !a.is_empty() => {
            let i = r.below(a.len());
            if let Value::Table(sub) = &mut a[i] {
                insert(sub, rest, v, r);
            }
        }
        _ => {}
    }
}

fn remove(t: &mut Table, addr: &str) {
    let parts: Vec<String> = addr.split('.').map(str::to_string).collect();
    let (last, head) = parts.split_last().unwrap();
    let parent = if head.is_empty() { Some(t) } else { get_mut(t, head).and_then(Value::as_table_mut) };
    if let Some(p) = parent {
        p.remove(last);
    }
}

/// A value as TOML inline text (floats that TOML cannot print as integers keep a point).
fn inline(v: &Value) -> String {
    match v {
        Value::Float(x) if x.is_nan() => "nan".into(),
        Value::Float(x) if x.is_infinite() => if *x > 0.0 { "inf" } else { "-inf" }.into(),
        Value::Float(x) => format!("{x:?}"),
        Value::Array(a) => format!("[{}]", a.iter().map(inline).collect::<Vec<_>>().join(", ")),
        Value::Table(t) => format!("{{ {} }}", t.iter().map(|(k, v)| format!("{k} = {}", inline(v))).collect::<Vec<_>>().join(", ")),
        other => other.to_string(),
    }
}

/// The tree as TOML text, one key per line, and the line of every key and table header.
fn write(tree: &Table) -> (String, BTreeMap<String, Vec<usize>>) {
    struct W {
        out: Vec<String>,
        lines: BTreeMap<String, Vec<usize>>,
    }
    impl W {
        fn line(&mut self, norm: String, text: String) {
            self.out.push(text);
            self.lines.entry(norm).or_default().push(self.out.len());
        }
        fn table(&mut self, header: &str, norm: &str, t: &Table, array: bool) {
            if !header.is_empty() {
                let h = if array { format!("[[{header}]]") } else { format!("[{header}]") };
                self.line(norm.to_string(), h);
            }
            let key = |k: &str| if norm.is_empty() { k.to_string() } else { format!("{norm}.{k}") };
            for (k, v) in t.iter().filter(|(_, v)| !is_table_like(v)) {
                self.line(key(k), format!("{k} = {}", inline(v)));
            }
            for (k, v) in t.iter().filter(|(_, v)| is_table_like(v)) {
                let h = if header.is_empty() { k.clone() } else { format!("{header}.{k}") };
                match v {
                    Value::Table(sub) => self.table(&h, &key(k), sub, false),
                    Value::Array(a) => {
                        for (i, e) in a.iter().enumerate() {
                            self.table(&h, &format!("{}[{i}]", key(k)), e.as_table().unwrap(), true);
                        }
                    }
                    _ => unreachable!(),
                }
            }
        }
    }
    fn is_table_like(v: &Value) -> bool {
        v.is_table() || matches!(v, Value::Array(a) if !a.is_empty() && a.iter().all(Value::is_table))
    }
    let mut w = W { out: vec![], lines: BTreeMap::new() };
    w.table("", "", tree, false);
    (w.out.join("\n") + "\n", w.lines)
}

// ---------------------------------------------------------------- outcomes

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    CaseError,
    SetupError,
    TooLarge,
    Ran,
    SolverStop,
}

/// The error names a real key or table, with its line where the fuzzer wrote it.
fn check_error(input: &Input, e: &CaseError, schema: &Schema) -> Result<(), String> {
    let (line, inner) = match e {
        CaseError::AtLine { line, source } => (Some(*line), source.as_ref()),
        other => (None, other),
    };
    let lines_of = |key: &str| input.lines.get(key).cloned().unwrap_or_default();
    match inner {
        CaseError::Invalid { key, .. } => {
            let n = normalize(key);
            let known = schema.keys.contains_key(&n) || schema.tables.contains(&n) || schema.arrays.contains(&n) || n == "name" || n == "dim";
            if !known {
                return Err(format!("`Invalid` names `{key}`, not a key of the schema"));
            }
            let written = lines_of(key);
            // a key the text holds (and no override set) has its line
            let overridden = input.overrides.iter().any(|o| indexed(o.split('=').next().unwrap_or("")) == *key);
            if !written.is_empty() && !overridden && !line.is_some_and(|l| written.contains(&l)) {
                return Err(format!("`{key}` is on line(s) {written:?} of the text, the error says {line:?}"));
            }
            // one it does not hold may be located at a table that encloses it
            if let Some(l) = line {
                let tables: Vec<usize> = key.char_indices().filter(|&(_, c)| c == '.' || c == '[').flat_map(|(i, _)| lines_of(&key[..i])).collect();
                if !written.contains(&l) && !tables.contains(&l) {
                    return Err(format!("`{key}` located at line {l}, which holds neither it ({written:?}) nor a table enclosing it ({tables:?})"));
                }
            }
            Ok(())
        }
        CaseError::Parse(m) => {
            // serde: "unknown field `x`, … in `sph`", "invalid type: … in `sph.order`",
            // "missing field `end` in `time`"
            let named: Vec<&str> = m.split('`').skip(1).step_by(2).collect();
            let names_key = named.iter().any(|k| {
                let n = normalize(k);
                schema.keys.contains_key(&n) || schema.tables.contains(&n) || schema.arrays.contains(&n) || input.text.contains(&format!("\n{k} =")) || input.overrides.iter().any(|o| o.contains(k))
            });
            if !names_key {
                return Err(format!("schema error names no key: {m}"));
            }
            if m.starts_with("invalid TOML") && line.is_none() {
                return Err(format!("a TOML error without its line: {m}"));
            }
            Ok(())
        }
        CaseError::BadOverride(o) => {
            if input.overrides.iter().any(|x| x == o) {
                Ok(())
            } else {
                Err(format!("bad override `{o}` is not one of {:?}", input.overrides))
            }
        }
        CaseError::AtLine { .. } => Err("nested line".into()),
    }
}

fn run(input: &Input) -> Result<Outcome, String> {
    let schema = &corpus().schema;
    let case = match Case::from_toml_str(&input.text, &input.overrides) {
        Ok(c) => c,
        Err(e) => return check_error(input, &e, schema).map(|_| Outcome::CaseError),
    };
    // a mutation may refine the spacing or grow a block: estimate before allocating
    let dx = case.particles.spacing;
    let (walls, _) = case.walls_and_fluid();
    let nn = case.sph.neighbours.unwrap_or(25.0);
    let h_over_dx = case.sph.h.map_or(sphi_core::setup::lattice::smoothing_length_in(case.dim, nn, 1.0), |h| h / dx);
    // the default layers cover the support (at most 3h: the quintic spline); the walls may
    // hold as many particles as the world's limit below (a 3D tank's walls outnumber its water)
    let layers = walls.iter().map(|w| w.layers.unwrap_or(0) as f64).fold((3.0 * h_over_dx).ceil().max(1.0), f64::max);
    if !(fluid_estimate(&case) < MAX_STEPPED as f64 && wall_estimate(&case) * layers < 2.0 * MAX_STEPPED as f64 && h_over_dx < 6.0) {
        return Ok(Outcome::TooLarge);
    }
    if case.initial.file.is_some() {
        return Ok(Outcome::TooLarge);
    }
    match case.dim {
        3 => step_world::<3>(input, &case, schema),
        _ => step_world::<2>(input, &case, schema),
    }
}

/// Build the case's world and run it `STEPS` steps (see [`run`]).
fn step_world<const D: usize>(input: &Input, case: &Case, schema: &Schema) -> Result<Outcome, String> {
    let mut world = match sphi_core::setup::build::<D>(case) {
        Ok(w) => w,
        // as sphi reports it: located in the case text
        Err(e) => return check_error(input, &sphi_core::case::locate(&input.text, e), schema).map(|_| Outcome::SetupError),
    };
    if world.particles().pos.len() > 2 * MAX_STEPPED {
        return Ok(Outcome::TooLarge);
    }
    for _ in 0..STEPS {
        if let Err(e) = world.step() {
            let names_particle = match &e {
                SolverError::NonFinite { particle, .. } | SolverError::Escaped { particle, .. } | SolverError::TooFewNeighbours { particle, .. } => *particle < world.particles().pos.len() + 1,
                // the run as a whole: the time step, or the guards' removal count
                SolverError::DtCollapse { .. } | SolverError::TooManyRemoved { .. } => true,
                #[allow(unreachable_patterns)]
                _ => false,
            };
            return if names_particle { Ok(Outcome::SolverStop) } else { Err(format!("solver error {e}")) };
        }
    }
    let p = world.particles();
    let fluid: Vec<usize> = (0..p.pos.len()).filter(|&i| p.kind[i].is_fluid()).collect();
    if let Some(&i) = fluid.iter().find(|&&i| !(p.pos[i].iter().all(|x| x.is_finite()) && p.vel[i].iter().all(|x| x.is_finite()) && p.rho[i].is_finite() && p.p[i].is_finite())) {
        return Err(format!("{STEPS} steps ran, but particle {i} has non-finite fields"));
    }
    Ok(Outcome::Ran)
}

fn seed() -> u64 {
    match std::env::var("FUZZ_SEED").as_deref() {
        Ok("random") => std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(1, |d| d.as_nanos() as u64),
        Ok(s) => s.parse().unwrap_or(0x5eed),
        Err(_) => 0x5eed,
    }
}

/// The tables and keys a tree holds (array indices dropped).
fn shape(t: &Table) -> BTreeSet<String> {
    let mut ls = vec![];
    leaves("", "", t, &mut ls);
    ls.into_iter().map(|(_, n)| n).collect()
}

#[test]
fn every_small_base_runs() {
    let c = corpus();
    // a shipped case left out has its keys covered by the bases
    for (name, tree) in &c.left_out {
        let covered: BTreeSet<String> = c.bases.iter().flat_map(|(_, t)| shape(t)).collect();
        let missing: Vec<String> = shape(tree).into_iter().filter(|k| !covered.contains(k)).collect();
        assert!(missing.is_empty(), "cases/{name} cannot be made small, and its keys {missing:?} are in no other base");
        eprintln!("cases/{name}: left out (no coarser spacing validates); its keys are in the other bases");
    }
    // the bases themselves: valid, small, and 20 steps with finite fields
    for (name, tree) in &corpus().bases {
        let t0 = std::time::Instant::now();
        let (text, lines) = write(tree);
        let input = Input { base: name.clone(), text, overrides: vec![], touched: vec![], lines };
        assert_eq!(run(&input), Ok(Outcome::Ran), "{name}: {}", input.text);
        eprintln!("{name}: Δx {} m, {:.2} s", spacing(tree), t0.elapsed().as_secs_f64());
    }
}

#[test]
fn structured_inputs_give_named_errors_or_runs() {
    let n: usize = std::env::var("FUZZ_INPUTS").ok().and_then(|s| s.parse().ok()).unwrap_or(3000);
    let seed = seed();
    let t0 = std::time::Instant::now();
    let results: Vec<(usize, Input, Result<Outcome, String>)> = (0..n)
        .into_par_iter()
        .map(|k| {
            let mut r = Rng(seed ^ (k as u64).wrapping_mul(0xa076_1d64_78bd_642f));
            let input = mutate(&mut r);
            let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(&input))).unwrap_or_else(|p| {
                Err(format!("panic: {}", p.downcast_ref::<String>().cloned().or(p.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default()))
            });
            // keep the text of a failure only (10^5 inputs)
            let input = if out.is_ok() { Input { text: String::new(), lines: BTreeMap::new(), ..input } } else { input };
            (k, input, out)
        })
        .collect();
    let mut tally: BTreeMap<Outcome, usize> = BTreeMap::new();
    let mut ran_tables: BTreeSet<String> = BTreeSet::new();
    let mut failures = vec![];
    for (k, input, out) in &results {
        match out {
            Ok(o) => {
                *tally.entry(*o).or_default() += 1;
                if matches!(o, Outcome::Ran | Outcome::SolverStop) {
                    ran_tables.extend(input.touched.iter().map(|t| t.split('.').next().unwrap_or("").to_string()));
                }
            }
            Err(m) => failures.push(format!("input {k} (FUZZ_SEED={seed}), base {}: {m}\noverrides {:?}\n{}", input.base, input.overrides, input.text)),
        }
    }
    eprintln!("fuzz_schema: {n} inputs, seed {seed}, {:.1} s: {tally:?}; tables changed in runs: {ran_tables:?}", t0.elapsed().as_secs_f64());
    assert!(failures.is_empty(), "{} of {n} inputs broke the rules; the first:\n{}", failures.len(), failures[0]);
    // the fuzzer reaches the set-up and the time loop, and changes every table there
    let ran = tally.get(&Outcome::Ran).copied().unwrap_or(0) + tally.get(&Outcome::SolverStop).copied().unwrap_or(0);
    // (about a fifth do; most edits make an invalid case, which is what they test)
    assert!(ran * 10 >= n, "only {ran} of {n} inputs reached the time loop");
    if n >= 2000 {
        let schema = &corpus().schema;
        let heads: BTreeSet<String> = schema.keys.keys().map(|k| k.split('.').next().unwrap().to_string()).filter(|h| schema.tables.contains(h) || schema.arrays.contains(h)).collect();
        let missed: Vec<&String> = heads.iter().filter(|h| !ran_tables.contains(*h)).collect();
        assert!(missed.is_empty(), "tables never changed in an input that ran: {missed:?}");
    }
}
