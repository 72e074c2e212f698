#!/usr/bin/env python3
"""Checks the batch-engine files without the engines (CI runs it; actionlint cannot be installed
here): the GitHub workflows and local actions under .github/, and the Slurm scripts.

- every workflow parses; every job has `runs-on`, `timeout-minutes` and steps, each step one of
  `uses` or `run`; `needs` names jobs that exist, without a cycle; `needs.J.outputs.O` names a
  job J the job needs and an output J declares; `matrix.*` and `strategy.job-total` appear only
  in matrix jobs; a local action (`uses: ./...`) exists and is given only inputs it declares;
- every `run` script is valid bash (`bash -n`, with each `${{ ... }}` read as a word);
- every call of tools/shards.sh names a command and a phase it has (`tools/shards.sh phases`),
  `whole` only for a whole phase, `run` / `merge` only for a shardable one; reproduce.yml runs
  every phase, each in a job that depends (through `needs`) on the jobs of the phase before;
- the Slurm scripts are valid bash, and a dry run of tools/slurm/submit.sh submits every phase
  in order, each after the one before.

Exit 1 with one line per problem, naming the file and the job or step.
"""

import re
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
EXPR = re.compile(r"\$\{\{(.*?)\}\}", re.S)
problems = []


def problem(where, what):
    problems.append(f"{where}: {what}")


def phases():
    out = subprocess.run(
        ["bash", str(ROOT / "tools/shards.sh"), "phases"], capture_output=True, text=True, check=True
    ).stdout
    result = []
    for line in out.splitlines():
        m = re.match(r"(\w+) \((shards|whole)\):", line)
        if m:
            result.append((m.group(1), m.group(2) == "shards"))
    return result


def bash_ok(script):
    text = EXPR.sub("X", script)
    r = subprocess.run(["bash", "-n"], input=text, capture_output=True, text=True)
    return r.returncode == 0, r.stderr.strip()


def shards_calls(script):
    """The argument lists of the tools/shards.sh calls in a run script (after `$QUICK`)."""
    calls = []
    for line in EXPR.sub("X", script).splitlines():
        for m in re.finditer(r"tools/shards\.sh((?:\s+[^\s;|&)]+)*)", line):
            args = [a for a in m.group(1).split() if a not in ("$QUICK", "--quick", '"${quick[@]}"')]
            calls.append(args)
    return calls


def check_local_action(where, uses, given):
    path = ROOT / uses / "action.yml"
    if not path.is_file():
        problem(where, f"local action {uses} has no action.yml")
        return
    action = yaml.safe_load(path.read_text())
    declared = set((action.get("inputs") or {}).keys())
    for k in given:
        if k not in declared:
            problem(where, f"input '{k}' is not one of {uses}'s ({', '.join(sorted(declared)) or 'none'})")
    for i, step in enumerate(action.get("runs", {}).get("steps", [])):
        swhere = f"{path.relative_to(ROOT)} step {i + 1}"
        if "run" in step:
            if "shell" not in step:
                problem(swhere, "a composite action's run step needs `shell`")
            ok, err = bash_ok(step["run"])
            if not ok:
                problem(swhere, f"not valid bash: {err}")


def check_workflow(path, all_phases):
    rel = path.relative_to(ROOT)
    wf = yaml.safe_load(path.read_text())
    # YAML 1.1 reads the key `on` as True.
    if "on" not in wf and True not in wf:
        problem(rel, "no `on`")
    jobs = wf.get("jobs") or {}
    if not jobs:
        problem(rel, "no jobs")
    needs = {}
    for name, job in jobs.items():
        n = job.get("needs", [])
        needs[name] = [n] if isinstance(n, str) else list(n)
        for d in needs[name]:
            if d not in jobs:
                problem(f"{rel} job {name}", f"needs '{d}', which is not a job")
    # Cycles, and the transitive needs.
    closure = {}

    def deps(j, seen=()):
        if j in seen:
            problem(f"{rel} job {j}", "its needs form a cycle")
            return set()
        if j not in closure:
            s = set()
            for d in needs.get(j, []):
                if d in jobs:
                    s |= {d} | deps(d, seen + (j,))
            closure[j] = s
        return closure[j]

    for j in jobs:
        deps(j)
    phase_jobs = {}
    for name, job in jobs.items():
        where = f"{rel} job {name}"
        for key in ("runs-on", "timeout-minutes", "steps"):
            if key not in job:
                problem(where, f"no `{key}`")
        text = yaml.safe_dump(job)
        is_matrix = "matrix" in (job.get("strategy") or {})
        for expr in EXPR.findall(text):
            if re.search(r"(?<![\w.])(matrix\.|strategy\.job-total)", expr) and not is_matrix:
                problem(where, f"`{expr.strip()}` outside a matrix job")
            for m in re.finditer(r"needs\.([\w-]+)\.outputs\.([\w-]+)", expr):
                j, o = m.groups()
                if j not in needs[name]:
                    problem(where, f"reads needs.{j} without needing it")
                elif o not in (jobs[j].get("outputs") or {}):
                    problem(where, f"reads output '{o}', which job {j} does not declare")
        for i, step in enumerate(job.get("steps", [])):
            swhere = f"{where} step {i + 1}"
            if ("uses" in step) == ("run" in step):
                problem(swhere, "needs exactly one of `uses` and `run`")
            uses = step.get("uses", "")
            if uses.startswith("./"):
                check_local_action(swhere, uses, (step.get("with") or {}).keys())
            if "run" in step:
                ok, err = bash_ok(step["run"])
                if not ok:
                    problem(swhere, f"not valid bash: {err}")
                for args in shards_calls(step["run"]):
                    check_shards_call(swhere, args, all_phases)
                    if len(args) >= 2 and args[0] in ("whole", "run", "merge"):
                        phase_jobs.setdefault(args[1], set()).add(name)
    return phase_jobs, closure


def check_shards_call(where, args, all_phases):
    shardable = dict(all_phases)
    if not args:
        problem(where, "tools/shards.sh without a command")
        return
    cmd = args[0]
    if cmd in ("phases", "outputs"):
        return
    if cmd not in ("whole", "run", "merge"):
        problem(where, f"tools/shards.sh has no command '{cmd}'")
        return
    if len(args) < 2 or args[1] not in shardable:
        problem(where, f"tools/shards.sh {cmd}: no phase '{args[1] if len(args) > 1 else ''}'")
        return
    phase = args[1]
    if cmd in ("run", "merge") and not shardable[phase]:
        problem(where, f"tools/shards.sh {cmd} {phase}: that phase runs whole")
    if cmd == "run" and len(args) != 5:
        problem(where, f"tools/shards.sh run takes PHASE I N DIR, not {' '.join(args[1:])}")


def check_order(rel, phase_jobs, closure, all_phases):
    names = [p for p, _ in all_phases]
    for p in names:
        if p not in phase_jobs:
            problem(rel, f"phase '{p}' runs in no job")
    for before, after in zip(names, names[1:]):
        for j in phase_jobs.get(after, ()):
            for b in phase_jobs.get(before, ()):
                if b != j and b not in closure.get(j, set()):
                    problem(f"{rel} job {j}", f"runs phase '{after}' without needing job {b} (phase '{before}')")


def check_slurm(all_phases):
    for f in sorted((ROOT / "tools/slurm").iterdir()):
        r = subprocess.run(["bash", "-n", str(f)], capture_output=True, text=True)
        if r.returncode != 0:
            problem(f.relative_to(ROOT), f"not valid bash: {r.stderr.strip()}")
    r = subprocess.run(
        ["bash", str(ROOT / "tools/slurm/submit.sh"), "3"],
        capture_output=True,
        text=True,
        env={"FIF_SLURM_DRY": "1", "PATH": "/usr/bin:/bin"},
    )
    if r.returncode != 0:
        problem("tools/slurm/submit.sh", f"dry run failed: {r.stderr.strip()}")
        return
    jobs = []
    for line in r.stdout.splitlines():
        m = re.match(r"\[(\d+)\] sbatch (.*)", line)
        if m:
            words = m.group(2).split()
            dep = next((w.split(":")[1] for w in words if w.startswith("--dependency=afterok:")), None)
            i = words.index("tools/slurm/reproduce.sbatch")
            jobs.append((m.group(1), dep, words[i + 1], words[i + 2]))
    seen = [p for _, _, _, p in jobs]
    order = [p for i, p in enumerate(seen) if i == 0 or seen[i - 1] != p]
    if order != [p for p, _ in all_phases]:
        problem("tools/slurm/submit.sh", f"submits the phases {order}, not {[p for p, _ in all_phases]}")
    for (prev_id, _, _, _), (_, dep, step, phase) in zip(jobs, jobs[1:]):
        if dep != prev_id:
            problem("tools/slurm/submit.sh", f"{step} {phase} does not wait for job {prev_id}")
    for _, _, step, phase in jobs:
        if step in ("run", "merge") and not dict(all_phases)[phase]:
            problem("tools/slurm/submit.sh", f"{step} {phase}: that phase runs whole")


def main():
    all_phases = phases()
    if not all_phases:
        problem("tools/shards.sh", "`phases` lists no phase")
    for path in sorted((ROOT / ".github/workflows").glob("*.yml")):
        phase_jobs, closure = check_workflow(path, all_phases)
        if path.name == "reproduce.yml":
            check_order(path.relative_to(ROOT), phase_jobs, closure, all_phases)
    check_slurm(all_phases)
    for p in problems:
        print(p)
    if problems:
        sys.exit(1)
    print(f"check_workflows: the workflows, the local actions and the Slurm scripts are consistent ({len(all_phases)} phases)")


if __name__ == "__main__":
    main()
