#!/usr/bin/env bash
# Batch rendering benchmark: files per second and peak memory of
# `strokex render DIR -o OUT`, against resvg run once per file.
#
# Run by hand from anywhere (it is not part of `cargo bench`):
#
#     bash crates/cli/benches/batch.sh [GENERATED_COUNT]
#
# Steps:
#  1. `cargo build --release -p strokex --bin strokex --example resvg_one`
#     (resvg_one: crates/cli/examples/resvg_one.rs, resvg 0.50 rendering one
#     SVG at its own size, the size `strokex render` uses too).
#  2. Sets:
#     (a) the resvg test suite, ../shared/corpus/resvg (skipped, with a
#         message, when absent; override with CORPUS=DIR);
#     (b) GENERATED_COUNT (default 1200) SVGs written by a deterministic
#         Python script (seeded): mixed fills, strokes, dashes, joins and
#         caps, linear and radial gradients, group opacity, sizes from 64 to
#         1024 px.
#  3. For each set: `strokex render SET -o OUT -q --jobs 1` and `--jobs 2`
#     (one process for the whole set; `--jobs 2` also with `--backend cpu`,
#     which skips the wgpu adapter probe of `--backend auto`), strokex once
#     per file (`strokex render IN OUT`, a process each, with the default
#     backend and with `--backend cpu`), and resvg_one once per file.
#     Each measurement runs under `/usr/bin/time -v`: the wall time gives
#     files/s, "Maximum resident set size" the peak memory (for the
#     per-file loops: of the largest single process, since time -v reports
#     the maximum over the waited-for children).
#  4. Prints a Markdown table (and writes it to $OUT_DIR/results.md).
#
# Environment: CORPUS (set (a)), OUT_DIR (default: a fresh temp dir, kept
# for inspection), REPEAT (runs per measurement, the best wall time is kept;
# default 3), STROKEX_BIN (the strokex binary to measure instead of the one
# step 1 builds, e.g. a copy built from an older commit, for before/after
# comparisons in one session). Nothing is written inside the repository
# except target/.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
count=${1:-1200}
corpus=${CORPUS:-$root/../shared/corpus/resvg}
out_dir=${OUT_DIR:-$(mktemp -d /tmp/strokex-batch.XXXXXX)}
repeat=${REPEAT:-3}
mkdir -p "$out_dir"

[ -x /usr/bin/time ] || { echo "batch.sh: needs /usr/bin/time (GNU time)" >&2; exit 1; }

echo "== building (release)" >&2
(cd "$root" && cargo build --release -p strokex --bin strokex --example resvg_one >&2)
strokex=${STROKEX_BIN:-$root/target/release/strokex}
resvg_one=$root/target/release/examples/resvg_one

echo "== generating $count SVGs" >&2
gen=$out_dir/generated
rm -rf "$gen"
python3 - "$gen" "$count" <<'PY'
import os, random, sys

out, n = sys.argv[1], int(sys.argv[2])
rng = random.Random(20261216)
os.makedirs(out, exist_ok=True)

def col():
    return "#%06x" % rng.randrange(1 << 24)

def pt(w, h):
    return "%.2f %.2f" % (rng.uniform(-0.1 * w, 1.1 * w), rng.uniform(-0.1 * h, 1.1 * h))

for i in range(n):
    w = rng.choice([64, 128, 200, 256, 300, 512, 1024])
    h = rng.choice([w, w * 3 // 4, w // 2])
    defs, body = [], []
    defs.append('<linearGradient id="l" x1="0" y1="0" x2="1" y2="1">'
                '<stop offset="0" stop-color="%s"/><stop offset="1" stop-color="%s"/>'
                '</linearGradient>' % (col(), col()))
    defs.append('<radialGradient id="r" cx="0.5" cy="0.5" r="0.6" spreadMethod="%s">'
                '<stop offset="0" stop-color="%s"/><stop offset="0.7" stop-color="%s" stop-opacity="0.5"/>'
                '<stop offset="1" stop-color="%s"/></radialGradient>'
                % (rng.choice(["pad", "reflect", "repeat"]), col(), col(), col()))
    for _ in range(rng.randint(3, 40)):
        kind = rng.random()
        fill = rng.choice([col(), col(), "url(#l)", "url(#r)", "none"])
        stroke = rng.choice(["none", col(), col(), "url(#l)"])
        sw = rng.choice([0.5, 1, 2, 4, 8, 16]) * w / 256
        attrs = 'fill="%s" stroke="%s" stroke-width="%.2f" stroke-linejoin="%s" stroke-linecap="%s"' % (
            fill, stroke, sw, rng.choice(["miter", "round", "bevel"]),
            rng.choice(["butt", "round", "square"]))
        if rng.random() < 0.25:
            attrs += ' stroke-dasharray="%.1f %.1f"' % (rng.uniform(1, 20), rng.uniform(1, 20))
        if rng.random() < 0.2:
            attrs += ' opacity="%.2f"' % rng.uniform(0.2, 0.9)
        if rng.random() < 0.3:
            attrs += ' fill-rule="evenodd"'
        if kind < 0.3:
            body.append('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" rx="%.1f" %s/>' % (
                rng.uniform(0, w), rng.uniform(0, h), rng.uniform(5, w / 2), rng.uniform(5, h / 2),
                rng.choice([0, 0, rng.uniform(1, 20)]), attrs))
        elif kind < 0.5:
            body.append('<circle cx="%.1f" cy="%.1f" r="%.1f" %s/>' % (
                rng.uniform(0, w), rng.uniform(0, h), rng.uniform(3, w / 4), attrs))
        else:
            d = ["M" + pt(w, h)]
            for _ in range(rng.randint(2, 12)):
                c = rng.random()
                if c < 0.4:
                    d.append("L" + pt(w, h))
                elif c < 0.7:
                    d.append("C%s %s %s" % (pt(w, h), pt(w, h), pt(w, h)))
                elif c < 0.85:
                    d.append("Q%s %s" % (pt(w, h), pt(w, h)))
                else:
                    d.append("A%.1f %.1f 0 %d %d %s" % (rng.uniform(5, w / 3), rng.uniform(5, h / 3),
                                                       rng.randint(0, 1), rng.randint(0, 1), pt(w, h)))
            if rng.random() < 0.5:
                d.append("Z")
            body.append('<path d="%s" %s/>' % (" ".join(d), attrs))
    if rng.random() < 0.3:
        body = ['<g opacity="0.8" transform="rotate(%.1f %d %d)">' % (rng.uniform(-20, 20), w // 2, h // 2)] + body + ["</g>"]
    with open(os.path.join(out, "g%04d.svg" % i), "w") as f:
        f.write('<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d"><defs>%s</defs>%s</svg>\n'
                % (w, h, "".join(defs), "".join(body)))
PY

# measure NAME COMMAND...: best wall time over $repeat runs, max RSS (KiB)
# of that run; prints "wall_s rss_kib".
measure() {
    local best="" rss="" log=$out_dir/time.log
    for _ in $(seq "$repeat"); do
        /usr/bin/time -v -o "$log" "$@" >/dev/null 2>"$out_dir/stderr.log" || true
        local wall kib
        wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {
            n = split($2, p, ":"); s = 0
            for (i = 1; i <= n; i++) s = s * 60 + p[i]
            print s }' "$log")
        kib=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$log")
        if [ -z "$best" ] || awk -v a="$wall" -v b="$best" 'BEGIN {exit !(a < b)}'; then
            best=$wall rss=$kib
        fi
    done
    echo "$best $rss"
}

per_file() { # per_file SET OUT CMD...: runs `CMD... IN.svg OUT.png` per file
    local set=$1 out=$2
    shift 2
    find "$set" -name '*.svg' -print0 | sort -z | while IFS= read -r -d '' f; do
        local rel=${f#"$set"/}
        mkdir -p "$out/$(dirname "$rel")"
        "$@" "$f" "$out/${rel%.svg}.png" 2>/dev/null || true
    done
}
export -f per_file

table=$out_dir/results.md
{
    echo "| set | files | renderer | wall s | files/s | peak RSS MiB | PNGs written |"
    echo "| --- | --- | --- | --- | --- | --- | --- |"
} >"$table"

row() { # row SET FILES LABEL OUTDIR COMMAND...: measure, append a table row
    local name=$1 n=$2 label=$3 dir=$4 wall kib pngs
    shift 4
    rm -rf "$dir"
    read -r wall kib < <(measure "$@")
    pngs=$(find "$dir" -name '*.png' 2>/dev/null | wc -l)
    awk -v s="$name" -v n="$n" -v l="$label" -v w="$wall" -v k="$kib" -v p="$pngs" \
        'BEGIN { printf "| %s | %d | %s | %.2f | %.1f | %.1f | %d |\n", s, n, l, w, n / w, k / 1024, p }' \
        | tee -a "$table" >&2
}

run_set() { # run_set NAME DIR
    local name=$1 set=$2 n o=$out_dir/$1
    n=$(find "$set" -name '*.svg' | wc -l)
    echo "== $name: $n files" >&2
    row "$name" "$n" "strokex batch --jobs 1" "$o/j1" "$strokex" render "$set" -o "$o/j1" -q --jobs 1
    row "$name" "$n" "strokex batch --jobs 2" "$o/j2" "$strokex" render "$set" -o "$o/j2" -q --jobs 2
    row "$name" "$n" "strokex batch --jobs 2 --backend cpu" "$o/j2c" "$strokex" render "$set" -o "$o/j2c" -q --jobs 2 --backend cpu
    # shellcheck disable=SC2016
    row "$name" "$n" "strokex render, a process per file" "$o/sx" \
        bash -c 'per_file "$@"' per_file "$set" "$o/sx" "$strokex" render -q
    # shellcheck disable=SC2016
    row "$name" "$n" "strokex render --backend cpu, a process per file" "$o/sxc" \
        bash -c 'per_file "$@"' per_file "$set" "$o/sxc" "$strokex" render -q --backend cpu
    # shellcheck disable=SC2016
    row "$name" "$n" "resvg_one, a process per file" "$o/rv" \
        bash -c 'per_file "$@"' per_file "$set" "$o/rv" "$resvg_one"
}

if [ -d "$corpus" ]; then
    run_set resvg "$corpus"
else
    echo "batch.sh: skipped the resvg suite: $corpus is absent" >&2
fi
run_set generated "$gen"

echo >&2
echo "machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')" | tee -a "$table" >&2
echo "outputs and logs: $out_dir" >&2
cat "$table"
