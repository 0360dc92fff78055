#!/usr/bin/python3
"""Fuzzed inputs (issue #17): malformed inputs derived from the shipped case files.

Every input must end in exit 2 with a message that names the file at fault, or in a run that
starts correctly (exit 0 after --max-steps steps, or exit 1: a numerical stop with its diagnostic).
A crash (signal, abort), a hang (timeout), an internal error (exit 3: an exception that is not an
input error) or an input error that does not name its file is a defect; the test fails on any.

Corpus: for each shipped case, deterministic mutations (seeded) of its case.toml, its geometry
and the reference curves its validation reads:
  delete_key, wrong_type, wrong_unit, missing_unit, bad_number (negative, zero, huge, NaN, inf),
  truncate, invalid_utf8, duplicate_table, duplicate_key, unknown_key, unknown_kind,
  geometry_missing, geometry_garbage, and for the references (checked by `validate --check`):
  reference_missing, reference_empty, reference_text, reference_one_column, reference_unsorted.

usage: fuzz_inputs.py --mpsfem BUILD/app/mpsfem --source REPO [--reference-dir DIR] [--count N]
"""
import argparse
import collections
import concurrent.futures
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

CASES = ["cantilever", "still_water", "hydrostatic_plate", "antoci_gate", "dam_break", "liao_2d", "sloshing_baffle"]
KEY_LINE = re.compile(r"^(\s*)([A-Za-z0-9_.\"-]+)(\s*=\s*)(.+?)\s*(#.*)?$")
TABLE_LINE = re.compile(r"^\s*\[[^\[\]]+\]\s*(#.*)?$")
QUANTITY = re.compile(r'^"([-+0-9.eE]+)\s*([^"]+)"$')
NUMBER = re.compile(r"^[-+]?[0-9.]+([eE][-+]?[0-9]+)?$")
TOML_MUTATIONS = ["delete_key", "wrong_type", "wrong_unit", "missing_unit", "bad_number", "truncate", "invalid_utf8",
                  "duplicate_table", "duplicate_key", "unknown_key", "unknown_kind", "geometry_missing",
                  "geometry_garbage"]
REFERENCE_MUTATIONS = ["reference_missing", "reference_empty", "reference_text", "reference_one_column",
                       "reference_unsorted"]


def key_lines(lines):
    """Indices of single-line `key = value` lines (not inside a multi-line array)."""
    out, depth = [], 0
    for i, line in enumerate(lines):
        code = line.split("#")[0]
        if depth > 0:
            depth = max(0, depth + code.count("[") - code.count("]"))
            continue
        m = KEY_LINE.match(line)
        if m and not line.strip().startswith("#"):
            opened = code.count("[") - code.count("]")
            if opened > 0:
                depth = opened
            else:
                out.append(i)
    return out


def replace_value(line, value):
    m = KEY_LINE.match(line)
    return f"{m.group(1)}{m.group(2)}{m.group(3)}{value}\n"


def mutate_toml(text, kind, rng):
    """(bytes, line) of the case file after one mutation of `kind` (line: the line it changed, None
    for a whole-file mutation), or None if the file offers none."""
    lines = text.splitlines(keepends=True)
    keys = key_lines(lines)
    pick = lambda pred: [i for i in keys if pred(KEY_LINE.match(lines[i]))]
    if kind == "delete_key":
        i = rng.choice(keys)
        del lines[i]
    elif kind == "wrong_type":
        i = rng.choice(keys)
        lines[i] = replace_value(lines[i], rng.choice(['"text"', "true", "[1, 2]", "{ a = 1 }", "42", '"5 mm"', "[]"]))
    elif kind == "wrong_unit":
        c = pick(lambda m: QUANTITY.match(m.group(4)))
        if not c:
            return None
        i = rng.choice(c)
        num, unit = QUANTITY.match(KEY_LINE.match(lines[i]).group(4)).groups()
        wrong = [u for u in ["parsec", "kg", "s", "m/s", "Pa", "1/s", "mm/", "°", "m"] if u != unit.strip()]
        lines[i] = replace_value(lines[i], f'"{num} {rng.choice(wrong)}"')
    elif kind == "missing_unit":
        c = pick(lambda m: QUANTITY.match(m.group(4)))
        if not c:
            return None
        i = rng.choice(c)
        num = QUANTITY.match(KEY_LINE.match(lines[i]).group(4)).group(1)
        lines[i] = replace_value(lines[i], rng.choice([f'"{num}"', num]))
    elif kind == "bad_number":
        c = pick(lambda m: QUANTITY.match(m.group(4)) or NUMBER.match(m.group(4)))
        if not c:
            return None
        i = rng.choice(c)
        value = KEY_LINE.match(lines[i]).group(4)
        bad = rng.choice(["-1", "0", "1e300", "-1e300", "nan", "inf", "-inf", "1e-300"])
        q = QUANTITY.match(value)
        lines[i] = replace_value(lines[i], f'"{bad} {q.group(2)}"' if q else bad)
    elif kind == "truncate":
        data = "".join(lines)
        return data[: rng.randrange(1, max(2, len(data)))].encode(), None
    elif kind == "invalid_utf8":
        data = "".join(lines).encode()
        at = rng.randrange(0, len(data))
        return data[:at] + rng.choice([b"\xff", b"\xc3\x28", b"\xed\xa0\x80", b"\xf8\x88\x80\x80\x80"]) + data[at:], None
    elif kind == "duplicate_table":
        tables = [i for i, l in enumerate(lines) if TABLE_LINE.match(l)]
        if not tables:
            return None
        lines.append("\n" + lines[rng.choice(tables)])
        return "".join(lines).encode(), None
    elif kind == "duplicate_key":
        i = rng.choice(keys)
        lines.insert(i + 1, lines[i])
    elif kind == "unknown_key":
        tables = [i for i, l in enumerate(lines) if TABLE_LINE.match(l)]
        i = rng.choice(tables) + 1 if tables else 0
        lines.insert(i, "bogus_key = 1\n")
        i = max(i - 1, 0)  # reported as its table's header line (the original text's numbering)
    elif kind == "unknown_kind":
        c = pick(lambda m: m.group(2) in ("kind", "scheme", "interpolation", "element_shape", "plane_model", "ppe_solver"))
        if not c:
            return None
        i = rng.choice(c)
        lines[i] = replace_value(lines[i], '"bogus"')
    elif kind == "geometry_missing":
        c = pick(lambda m: m.group(2) == "geometry")
        if not c:
            return None
        i = rng.choice(c)
        lines[i] = replace_value(lines[i], '"geometry/missing.geo"')
    else:
        raise ValueError(kind)
    return "".join(lines).encode(), i


def table_of(lines, i):
    """The [table] header above line i ('' at the top)."""
    for k in range(min(i, len(lines) - 1), -1, -1):
        if TABLE_LINE.match(lines[k]):
            return lines[k].strip().strip("[]").split("#")[0].strip()
    return ""


def reference_files(case_toml_text):
    return re.findall(r'^\s*file\s*=\s*"([^"]+)"', case_toml_text, flags=re.M)


def mutate_reference(path, kind, rng):
    if kind == "reference_missing":
        os.remove(path)
    elif kind == "reference_empty":
        open(path, "w").close()
    elif kind == "reference_text":
        open(path, "w").write("time,value\nabc,def\nno numbers here\n")
    elif kind == "reference_one_column":
        rows = [re.split(r"[,;\s]+", l.strip())[0] for l in open(path, errors="replace").read().splitlines() if l.strip()]
        open(path, "w").write("\n".join(rows) + "\n")
    elif kind == "reference_unsorted":
        rows = [l for l in open(path, errors="replace").read().splitlines() if l.strip()]
        head = [r for r in rows if not re.match(r"^\s*[-+0-9.]", r)]
        data = [r for r in rows if re.match(r"^\s*[-+0-9.]", r)]
        if len(data) < 3:
            return False
        data[0], data[-1] = data[-1], data[0]
        open(path, "w").write("\n".join(head + data) + "\n")
    return True


def build_corpus(source, reference_dir, count, seed, work):
    """(case, kind, case_dir, ref_dir) for `count` inputs, written under work/."""
    rng = random.Random(seed)
    corpus = []
    kinds = [(k, "run") for k in TOML_MUTATIONS] + [(k, "check") for k in REFERENCE_MUTATIONS]
    n = 0
    while len(corpus) < count:
        case = CASES[n % len(CASES)]
        kind, mode = kinds[(n // len(CASES)) % len(kinds)]
        n += 1
        src = os.path.join(source, "cases", case)
        dst = os.path.join(work, f"{len(corpus):04d}_{case}_{kind}", case)
        shutil.copytree(src, dst, ignore=shutil.ignore_patterns("results", "README.md", "verification"))
        toml_path = os.path.join(dst, "case.toml")
        text = open(toml_path).read()
        ref_dir = reference_dir
        if mode == "run":
            if kind == "geometry_garbage":
                geos = [os.path.join(dp, f) for dp, _, fs in os.walk(os.path.join(dst, "geometry")) for f in fs
                        if f.endswith(".geo")]
                if not geos:
                    shutil.rmtree(os.path.dirname(dst))
                    continue
                open(rng.choice(geos), "w").write(rng.choice(["Point(1) = {0, 0, 0;\n", "garbage\n", "",
                                                              "Mesh.Algorithm = ;\nLine(1) = {1, 2};\n"]))
            else:
                mutated = mutate_toml(text, kind, rng)
                if mutated is None:
                    shutil.rmtree(os.path.dirname(dst))
                    continue
                data, line = mutated
                open(toml_path, "wb").write(data)
                # Where the changed line is read: `run --tier ci` reads neither [validation] nor
                # [tiers.full], and a base value that the ci tier overrides only at the full tier;
                # `validate --check` builds every run of a tier's study and reads its references.
                original = text.splitlines()
                table = table_of(original, line) if line is not None else ""
                m = KEY_LINE.match(original[line]) if line is not None and line < len(original) else None
                key = (table + "." if table else "") + (m.group(2).strip('"') if m else "")
                mode = ("check_both" if "validation" in key else "check_full" if table == "tiers.full"
                        else "run" if line is None or table == "tiers.ci" else "run_and_check_full")
        else:
            files = reference_files(text)
            if not files:
                shutil.rmtree(os.path.dirname(dst))
                continue
            ref_dir = os.path.join(os.path.dirname(dst), "reference_data")
            for top in sorted({f.split("/")[0] for f in files}):  # only the folders this case reads
                if os.path.isdir(os.path.join(reference_dir, top)):
                    shutil.copytree(os.path.join(reference_dir, top), os.path.join(ref_dir, top))
            target = os.path.join(ref_dir, rng.choice(files))
            if not os.path.exists(target) or not mutate_reference(target, kind, rng):
                shutil.rmtree(os.path.dirname(dst))
                continue
            files = [target]
        corpus.append((case, kind, mode, dst, ref_dir))
    return corpus


def run_one(mpsfem, item, timeout):
    case, kind, mode, case_dir, ref_dir = item
    out = os.path.join(os.path.dirname(case_dir), "out")
    run = [mpsfem, "run", case_dir, "--tier", "ci", "--max-steps", "2", "--out", out, "--reference-dir", ref_dir]
    check = lambda tier: [mpsfem, "validate", case_dir, "--tier", tier, "--check", "--no-plots", "--out", out,
                          "--reference-dir", ref_dir]
    cmds = {"run": [run], "check": [check("ci"), check("full")], "check_both": [check("ci"), check("full")],
            "check_full": [check("full")], "run_and_check_full": [check("full"), run]}[mode]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    for cmd in cmds:  # the first that does not start correctly decides
        try:
            p = subprocess.run(cmd, capture_output=True, timeout=timeout, env=env)
        except subprocess.TimeoutExpired:
            return item, "defect: hang (timeout)", " ".join(cmd[1:3])
        if p.returncode != 0:
            break
    err = p.stderr.decode(errors="replace")
    last = err.strip().splitlines()[-1] if err.strip() else ""
    if p.returncode < 0:
        return item, f"defect: killed by signal {-p.returncode}", last
    if p.returncode == 3 or "terminate called" in err or "internal error" in err:
        return item, "defect: internal error", last
    if p.returncode == 2:
        named = any(s in err for s in ("case.toml", ".geo", ref_dir, "reference", case_dir))
        return item, "input error, file named" if named else "defect: input error without its file", last
    if p.returncode == 0:
        return item, "ran", last
    if p.returncode == 1:
        return item, "ran, stopped numerically", last
    return item, f"defect: exit {p.returncode}", last


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mpsfem", required=True)
    ap.add_argument("--source", required=True, help="the repository root (cases/ under it)")
    ap.add_argument("--reference-dir", default=os.environ.get("MPSFEM_REFERENCE_DIR", ""),
                    help="the public reference data (default: $MPSFEM_REFERENCE_DIR)")
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=17)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds per input before it counts as a hang")
    ap.add_argument("--keep", action="store_true", help="keep the corpus folder")
    ap.add_argument("--list", default="", help="print every input whose outcome starts with this text")
    a = ap.parse_args()
    if not a.reference_dir or not os.path.isdir(a.reference_dir):
        sys.exit(f"fuzz: reference directory '{a.reference_dir}' not found (--reference-dir or $MPSFEM_REFERENCE_DIR)")
    work = tempfile.mkdtemp(prefix="mpsfem_fuzz_")
    corpus = build_corpus(a.source, a.reference_dir, a.count, a.seed, work)
    table = collections.Counter()
    defects = []
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for item, outcome, last in pool.map(lambda it: run_one(a.mpsfem, it, a.timeout), corpus):
            table[(item[1], outcome)] += 1
            if outcome.startswith("defect"):
                defects.append((item, outcome, last))
            elif a.list and outcome.startswith(a.list):
                print(f"{outcome}: {item[3]} ({item[1]}, {item[2]}): {last}")
    outcomes = sorted({o for _, o in table})
    print(f"# fuzzed inputs: {len(corpus)} from {len(CASES)} cases (seed {a.seed})\n")
    print("| mutation | " + " | ".join(outcomes) + " |\n|---|" + "---|" * len(outcomes))
    for kind in TOML_MUTATIONS + REFERENCE_MUTATIONS:
        print(f"| {kind} | " + " | ".join(str(table[(kind, o)]) for o in outcomes) + " |")
    totals = collections.Counter()
    for (_, o), n in table.items():
        totals[o] += n
    print("| total | " + " | ".join(str(totals[o]) for o in outcomes) + " |")
    for item, outcome, last in defects:
        print(f"\nDEFECT {outcome}: {item[3]} ({item[1]})\n  {last}")
    if a.keep or defects:
        print(f"\ncorpus kept in {work}")
    else:
        shutil.rmtree(work)
    sys.exit(1 if defects else 0)


if __name__ == "__main__":
    main()
