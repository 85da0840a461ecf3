#!/usr/bin/env python3
"""Where the page's bytes go: the code of a .wasm module per crate, raw and gzip.

    scripts/wasm-attribution.py MODULE.wasm [--top N] [--functions N] [--grep REGEX] [--modules CRATE]

MODULE must keep its `name` section. The page's build strips it, so build a copy with names and
optimise it as trunk does (docs/PERFORMANCE.md, "Where the page's bytes go"):

    CARGO_PROFILE_WASM_RELEASE_STRIP=false CARGO_ENCODED_RUSTFLAGS=... \\
        cargo build --profile wasm-release --target wasm32-unknown-unknown --bin dp-lab
    wasm-bindgen --target web --keep-debug --out-dir /tmp/wb \\
        target/wasm32-unknown-unknown/wasm-release/dp-lab.wasm
    web/node_modules/binaryen/bin/wasm-opt <index.html's features> --gufa -Oz -g \\
        /tmp/wb/dp-lab_bg.wasm -o /tmp/wb/named.wasm

Each function body is given to the crate its (demangled) name starts with; a generic function is
counted where it is instantiated under its own crate's name. "gzip" is the crate's code
compressed alone with gzip -9: near what leaving it out would save for a large crate (the
figures add up to more than the section's gzip size: code compresses better among more code).

`--grep REGEX` sums, and with `--functions` lists, the functions whose name matches (wherever
their crate: `lesson` takes in serde's and toml's code instantiated for the lesson's types);
`--modules CRATE` splits that crate's share by module (`dp_lab::lesson::check`).
"""
import argparse
import collections
import re
import zlib


def leb(b, i):
    """An unsigned LEB128 at b[i]: its value and the index after it."""
    value = shift = 0
    while True:
        byte = b[i]
        i += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if byte < 0x80:
            return value, i


def sections(data):
    """(id, start, size) of each section."""
    i, out = 8, []
    while i < len(data):
        sid = data[i]
        size, i = leb(data, i + 1)
        out.append((sid, i, size))
        i += size
    return out


def imported_functions(b):
    """How many functions the import section brings (they come first in the index space)."""
    n, j = leb(b, 0)
    count = 0
    for _ in range(n):
        for _ in range(2):  # module and field names
            length, j = leb(b, j)
            j += length
        kind = b[j]
        j += 1
        if kind == 0:  # function: a type index
            count += 1
            _, j = leb(b, j)
        elif kind == 1:  # table: element type, limits
            j += 1
            flags, j = leb(b, j)
            _, j = leb(b, j)
            if flags & 1:
                _, j = leb(b, j)
        elif kind == 2:  # memory: limits
            flags, j = leb(b, j)
            _, j = leb(b, j)
            if flags & 1:
                _, j = leb(b, j)
        elif kind == 3:  # global: type, mutability
            j += 2
    return count


def function_names(b):
    """Function index → name, from a `name` custom section's subsection 1."""
    length, j = leb(b, 0)
    if b[j:j + length] != b"name":
        return None
    j += length
    names = {}
    while j < len(b):
        sub = b[j]
        size, j = leb(b, j + 1)
        end = j + size
        if sub == 1:
            n, k = leb(b, j)
            for _ in range(n):
                index, k = leb(b, k)
                length, k = leb(b, k)
                names[index] = b[k:k + length].decode("utf-8", "replace")
                k += length
        j = end
    return names


def crate_of(name):
    """The crate a function's demangled name starts with (`<impl Trait for T>` counts as T's)."""
    m = re.match(r"<?&?(?:mut )?([A-Za-z_][A-Za-z0-9_]*)(?:\[[0-9a-f]+\])?::", name)
    return m.group(1) if m else "(other)"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("module")
    ap.add_argument("--top", type=int, default=30, help="crates listed")
    ap.add_argument("--functions", type=int, default=0, help="largest functions listed")
    ap.add_argument("--grep", help="only the functions whose name matches this regular expression")
    ap.add_argument("--modules", help="this crate's share by module (three path levels)")
    args = ap.parse_args()
    data = open(args.module, "rb").read()
    imports, names, bodies, code, data_section = 0, None, [], b"", b""
    for sid, start, size in sections(data):
        b = data[start:start + size]
        if sid == 2:
            imports = imported_functions(b)
        elif sid == 10:
            code = b
            n, j = leb(b, 0)
            for _ in range(n):
                length, j = leb(b, j)
                bodies.append((j, length))
                j += length
        elif sid == 11:
            data_section = b
        elif sid == 0 and names is None:
            names = function_names(b)
    if not names:
        raise SystemExit(f"{args.module} has no name section: build it with names (see --help)")
    groups = collections.defaultdict(list)
    pattern = re.compile(args.grep) if args.grep else None
    for k, body in enumerate(bodies):
        name = names.get(imports + k, "?")
        if pattern and not pattern.search(name):
            continue
        group = crate_of(name)
        if args.modules and group == args.modules:
            group = "::".join(re.sub(r"^<?&?(?:mut )?", "", name).split("::")[:3])
        groups[group].append(body)
    if pattern:
        picked = [b for parts in groups.values() for b in parts]
        alone = len(zlib.compress(b"".join(code[s:s + n] for s, n in picked), 9))
        print(f"/{args.grep}/: {len(picked)} functions, {sum(n for _, n in picked)} B raw, {alone} B gzip -9 alone")
    whole = len(zlib.compress(code, 9))
    print(f"code section {len(code)} B raw, {whole} B gzip -9; data section {len(data_section)} B raw, "
          f"{len(zlib.compress(data_section, 9))} B gzip -9 (the fonts are in it)")
    rows = []
    for crate, parts in groups.items():
        raw = sum(length for _, length in parts)
        alone = len(zlib.compress(b"".join(code[s:s + n] for s, n in parts), 9))
        rows.append((alone, raw, crate))
    print(f"{'gzip':>8} {'raw':>9}  crate (gzip: its code compressed alone)")
    for gz, raw, crate in sorted(rows, reverse=True)[:args.top]:
        print(f"{gz:8d} {raw:9d}  {crate}")
    if args.functions:
        ranked = sorted(((n, names.get(imports + k, "?")) for k, (_, n) in enumerate(bodies)), reverse=True)
        if pattern:
            ranked = [(n, name) for n, name in ranked if pattern.search(name)]
        for n, name in ranked[:args.functions]:
            print(f"{n:9d}  {name[:150]}")


if __name__ == "__main__":
    main()
