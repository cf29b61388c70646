#!/usr/bin/env python3
"""Structural checks for the autopark workspace (the rules of the issue "One house").

The issue asks that the code be a house a reader can walk through: files small enough
to hold in mind, no module cycles, a domain that reads no files itself, and engines that
stand on their own. This script checks those rules on the source tree, without cargo:

  1. At most three top-level `.rs` files in `crates/autopark/src` besides `lib.rs`
     (the rest lives in folders).
  2. No `.rs` file under `crates/*/src` (every workspace crate) over 700 lines.
  3. No function (free fn, method, nested fn) under `crates/*/src` over 150 lines,
     counted from the line of `fn` to the line of its closing brace. Bodies are found
     by brace matching that skips strings (raw strings too), char literals (not
     lifetimes) and comments (nested block comments too). Functions inside
     `#[cfg(test)]` code are counted and tagged "(test)"; declarations without a body
     are skipped.
  4. No file access (`std::fs`, `fs::...`, `File::open`, `File::create`, `OpenOptions`)
     in `crates/autopark/src` outside `crates/autopark/src/io/`; comments and string
     contents are ignored.
  5. No module cycles between the files of `crates/autopark/src`. Each file depends on
     the files its `use` trees, inline `crate::`/`super::`/`self::`/child-module paths
     and re-exports name. A path resolves to the deepest existing file, then through
     `use`/`pub use` chains (globs included) to the file that defines the item, so
     `use super::Polygon` in a sibling names `polygon.rs`, not `mod.rs`. A module root
     (`mod.rs`, `lib.rs`, `a.rs` beside `a/`) does not depend on its own descendants
     through its re-exports (`pub use`) or `mod` lines. `#[cfg(test)]` code is ignored
     (tests may reach anywhere). Every strongly connected component (Tarjan) of more
     than one file is reported with one example line per edge inside it. The graph
     between top-level folders/modules is printed as information only.
  6. The engine crates `crates/petri`, `crates/fuzzy`, `crates/genetic`,
     `crates/reeds-shepp` depend (normal, dev, build, target-specific) on no
     workspace crate.

Usage:  python3 scripts/check-structure.py [--verbose] [--root DIR]
        --verbose  also list every function over 100 lines and every file-level edge
        --root     the repository root (default: the parent of this script's folder)
Prints one line per violation (cycles with their edges indented below) and a summary;
exit status 1 when anything is violated, 0 otherwise. Python 3.11+ standard library.
"""
import argparse
import os
import re
import sys
import tomllib

MAX_TOP_LEVEL_FILES = 3
MAX_FILE_LINES = 700
MAX_FN_LINES = 150
VERBOSE_FN_LINES = 100
ENGINE_CRATES = ["petri", "fuzzy", "genetic", "reeds-shepp"]
WORKSPACE_CRATES = ["petri", "fuzzy", "genetic", "reeds_shepp", "autopark", "autopark-cli"]
DOMAIN = "crates/autopark/src"
IO_DIR = "io"

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
IDENT_CHARS = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_")


# --------------------------------------------------------------------------------------
# Lexing: blank out comments, strings and char literals, keep every offset and newline.
# --------------------------------------------------------------------------------------

def strip_rust(src):
    """Return `src` with comments, string and char literal contents replaced by spaces
    (newlines kept), so that offsets and line numbers stay those of the original."""
    out = list(src)
    n = len(src)
    i = 0

    def blank(a, b):
        for k in range(a, min(b, n)):
            if out[k] != "\n":
                out[k] = " "

    while i < n:
        c = src[i]
        nxt = src[i + 1] if i + 1 < n else ""
        if c == "/" and nxt == "/":
            j = src.find("\n", i)
            j = n if j < 0 else j
            blank(i, j)
            i = j
        elif c == "/" and nxt == "*":
            depth, j = 1, i + 2
            while j < n and depth:
                if src.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif src.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            blank(i, j)
            i = j
        elif c in "rbc" and (i == 0 or src[i - 1] not in IDENT_CHARS) and _raw_start(src, i):
            j = i + 1 if c == "r" else i + 2          # after the `r`
            hashes = 0
            while j < n and src[j] == "#":
                hashes, j = hashes + 1, j + 1
            close = '"' + "#" * hashes
            end = src.find(close, j + 1)
            end = n if end < 0 else end + len(close)
            blank(i, end)
            i = end
        elif c == '"':
            j = i + 1
            while j < n and src[j] != '"':
                j += 2 if src[j] == "\\" else 1
            blank(i, j + 1)
            i = j + 1
        elif c == "'":
            if nxt == "\\":                           # '\n', '\'', '\u{..}'
                j = src.find("'", i + 3)
                j = n if j < 0 else j
                blank(i, j + 1)
                i = j + 1
            elif i + 2 < n and src[i + 2] == "'" and nxt != "\n":   # 'x', '{', '"'
                blank(i, i + 3)
                i += 3
            else:                                     # lifetime or label: 'a, 'static
                i += 1
        else:
            i += 1
    return "".join(out)


def _raw_start(src, i):
    """Whether a raw string literal (r"..", r#".."#, br"..", cr#".."#) starts at i."""
    j = i
    if src[j] in "bc":
        j += 1
        if j >= len(src) or src[j] != "r":
            return False
    elif src[j] != "r":
        return False
    j += 1
    while j < len(src) and src[j] == "#":
        j += 1
    return j < len(src) and src[j] == '"'


class Source:
    """One Rust file: raw text, stripped text, brace matches, line lookup, test ranges."""

    def __init__(self, root, rel):
        self.rel = rel
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            self.text = f.read()
        self.lines = len(self.text.splitlines())
        self.code = strip_rust(self.text)
        self.line_starts = [0] + [m.end() for m in re.finditer("\n", self.code)]
        self.match = {}
        stack = []
        for m in re.finditer(r"[{}]", self.code):
            if m.group() == "{":
                stack.append(m.start())
            elif stack:
                o = stack.pop()
                self.match[o] = m.start()
        self.blocks = sorted(self.match.items())
        self.test_ranges, self.test_mods = self._cfg_test_items()

    def line(self, pos):
        lo, hi = 0, len(self.line_starts) - 1
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if self.line_starts[mid] <= pos:
                lo = mid
            else:
                hi = mid - 1
        return lo + 1

    def in_test(self, pos):
        return any(a <= pos <= b for a, b in self.test_ranges)

    def depth(self, pos):
        """Number of brace blocks enclosing pos."""
        return sum(1 for o, c in self.blocks if o < pos < c)

    def item_end(self, pos):
        """End offset of the item starting at pos: its `;` or the brace matching its
        first `{`, whichever comes first at bracket depth 0."""
        code, n, d = self.code, len(self.code), 0
        j = pos
        while j < n:
            ch = code[j]
            if ch in "([":
                d += 1
            elif ch in ")]":
                d -= 1
            elif ch == ";" and d <= 0:
                return j, None
            elif ch == "{" and d <= 0:
                return self.match.get(j, n - 1), j
            j += 1
        return n - 1, None

    def _cfg_test_items(self):
        ranges, ext_mods = [], []
        pat = re.compile(r"#\s*\[\s*cfg\s*\(\s*(?:test\s*\)|all\s*\(\s*test\b)")
        for m in pat.finditer(self.code):
            j = self._skip_attr(m.start())
            while True:                               # further attributes
                k = _skip_ws(self.code, j)
                if self.code.startswith("#", k):
                    j = self._skip_attr(k)
                else:
                    j = k
                    break
            end, brace = self.item_end(j)
            ranges.append((m.start(), end))
            mm = re.match(r"(?:pub\s*(?:\([^)]*\))?\s*)?mod\s+(" + IDENT + r")\s*;", self.code[j:])
            if mm:
                ext_mods.append(mm.group(1))
        return ranges, ext_mods

    def _skip_attr(self, pos):
        j = self.code.find("[", pos)
        d = 0
        while j < len(self.code):
            if self.code[j] == "[":
                d += 1
            elif self.code[j] == "]":
                d -= 1
                if d == 0:
                    return j + 1
            j += 1
        return j


def _skip_ws(s, j):
    while j < len(s) and s[j].isspace():
        j += 1
    return j


# --------------------------------------------------------------------------------------
# Rule 3: functions.
# --------------------------------------------------------------------------------------

FN_RE = re.compile(r"\bfn\s+(?:r#)?(" + IDENT + r")")
IMPL_RE = re.compile(r"\b(impl|trait)\b")


def impl_name(header, kind):
    """The self type of an `impl ... {` header (or the trait's name)."""
    h = header.strip()
    if kind == "trait":
        m = re.match(IDENT, h)
        return m.group() if m else "?"
    if h.startswith("<"):
        h = h[_angle_end(h, 0):]
    parts = _split_top(h, " for ")
    ty = parts[-1]
    ty = re.split(r"\bwhere\b", ty)[0]
    ty = re.sub(r"^(?:\s|&|'\w+|\bmut\b|\bdyn\b)+", "", ty)
    ty = ty.split("<")[0].strip()
    return ty.split("::")[-1].strip() or "?"


def _angle_end(s, i):
    d, j = 0, i
    while j < len(s):
        if s[j] == "<":
            d += 1
        elif s[j] == ">" and (j == 0 or s[j - 1] != "-"):
            d -= 1
            if d == 0:
                return j + 1
        j += 1
    return j


def _split_top(s, sep):
    d, parts, last = 0, [], 0
    for j, ch in enumerate(s):
        if ch == "<":
            d += 1
        elif ch == ">" and (j == 0 or s[j - 1] != "-"):
            d -= 1
        elif d == 0 and s.startswith(sep, j):
            parts.append(s[last:j])
            last = j + len(sep)
    parts.append(s[last:])
    return parts


def functions(src):
    """(qualified name, first line, last line, is_test) for every fn with a body."""
    code = src.code
    scopes = []                                       # (open, close, name)
    for m in IMPL_RE.finditer(code):
        k = m.start() - 1
        while k >= 0 and code[k].isspace():
            k -= 1
        before = code[max(0, k - 6):k + 1]
        if not (k < 0 or code[k] in "{};]" or re.search(r"\b(?:unsafe|pub|default|auto)$", before)):
            continue                                  # `impl Trait` in a type
        end, brace = src.item_end(m.end())
        if brace is None:
            continue
        scopes.append((brace, end, impl_name(code[m.end():brace], m.group(1))))
    fns = []
    for m in FN_RE.finditer(code):
        end, brace = src.item_end(m.end())
        if brace is None:
            continue                                  # declaration without a body
        fns.append((m.start(), brace, end, m.group(1)))
    out = []
    for start, brace, end, name in fns:
        outer = [(b, n) for s, b, e, n in fns if b < start < e]
        types = [(o, n) for o, c, n in scopes if o < start < c]
        enclosing = sorted([(b, n, "fn") for b, n in outer] + [(o, n, "ty") for o, n in types])
        qual = [n for _pos, n, _k in enclosing] + [name]
        out.append(("::".join(qual), src.line(start), src.line(end), src.in_test(start)))
    return out


# --------------------------------------------------------------------------------------
# Rule 4: file access in the domain.
# --------------------------------------------------------------------------------------

FS_RE = re.compile(
    r"\bstd\s*::\s*fs\b|(?<![\w:])fs\s*::\s*\w+|\bFile\s*::\s*(?:open|create|create_new|options)\b"
    r"|\bOpenOptions\b|\bstd\s*::\s*\{[^;]*?\bfs\b")


def fs_uses(src):
    seen = set()
    for m in FS_RE.finditer(src.code):
        ln = src.line(m.start())
        if ln in seen:
            continue
        seen.add(ln)
        snippet = re.sub(r"\s+", " ", m.group())[:40]
        yield ln, snippet, src.in_test(m.start())


# --------------------------------------------------------------------------------------
# Rule 5: the module graph.
# --------------------------------------------------------------------------------------

USE_RE = re.compile(r"\buse\b")
TOKEN_RE = re.compile(r"::|[{},*;]|\$?" + IDENT)
PATH_RE = re.compile(r"(?<![\w:.$])(\$?" + IDENT + r")((?:\s*::\s*(?:r#)?" + IDENT + r")+)")


def module_of(rel_in_src):
    """Module path (list of names) of a file given relative to src, or None."""
    parts = rel_in_src[:-3].split("/")
    if parts == ["lib"]:
        return []
    if parts[-1] == "mod":
        parts = parts[:-1]
    if parts[0] in ("main", "bin") or any(not re.fullmatch(IDENT, p) for p in parts):
        return None
    return parts


def parse_use_tree(tokens):
    """Leaves of a use tree: (segments, binding name or None for globs, token index)."""
    leaves = []
    pos = [0]

    def peek():
        return tokens[pos[0]][0] if pos[0] < len(tokens) else None

    def take():
        t = tokens[pos[0]]
        pos[0] += 1
        return t

    def tree(prefix):
        t = peek()
        if t is None:
            return
        if t == "{":
            take()
            while peek() not in (None, "}"):
                tree(prefix)
                if peek() == ",":
                    take()
            if peek() == "}":
                take()
            return
        if t == "*":
            leaves.append((prefix, None, take()[1]))
            return
        if t == "::":
            take()
            if not prefix:
                prefix = ["::"]
            tree(prefix)
            return
        if t in (",", "}"):
            return
        name, off = take()
        if peek() == "::":
            take()
            tree(prefix + [name])
            return
        alias = name
        if peek() == "as":
            take()
            if peek() not in (None, ",", "}"):
                alias = take()[0]
        if name == "self":
            leaves.append((prefix, alias if alias != "self" else (prefix[-1] if prefix else None), off))
        else:
            leaves.append((prefix + [name], alias, off))

    tree([])
    return leaves


class ModFile:
    """A file of the domain crate with what the module graph needs from it."""

    def __init__(self, src, mod):
        self.src = src
        self.rel = src.rel
        self.mod = mod
        self.uses = []            # (raw segments, binding, line, is_pub, scope module)
        self.inline = []          # (raw segments, line, scope module)
        self.defs = set()
        self.inline_mods = []     # (open, close, name) of non-test `mod x { }`
        self.bindings = {}        # name -> absolute path
        self.globs = []           # absolute module paths
        self.refs = []            # (absolute path, line, is_pub_use)


class ModuleGraph:
    def __init__(self, root, srcs):
        self.root = root
        self.files = {}           # rel -> ModFile
        self.by_mod = {}          # tuple(module) -> rel
        for s in srcs:
            mod = module_of(os.path.relpath(s.rel, DOMAIN).replace(os.sep, "/"))
            if mod is None:
                continue
            mf = ModFile(s, mod)
            self.files[s.rel] = mf
            key = tuple(mod)
            # `a.rs` and `a/mod.rs` both present is an error in Rust; keep the first
            self.by_mod.setdefault(key, s.rel)
        self._mark_test_files()
        for mf in self.files.values():
            self._scan(mf)
        for mf in self.files.values():
            self._bind(mf)
        self.edges = {}           # (a, b) -> first line in a
        for mf in self.files.values():
            self._edges(mf)

    def _mark_test_files(self):
        self.test_files = set()
        for mf in self.files.values():
            for name in mf.src.test_mods:
                key = tuple(mf.mod + [name])
                for rel, other in self.files.items():
                    if tuple(other.mod[:len(key)]) == key:
                        self.test_files.add(rel)
        for rel in self.test_files:
            del self.files[rel]
        self.by_mod = {k: v for k, v in self.by_mod.items() if v in self.files}

    def scope_at(self, mf, pos):
        names = [n for o, c, n in mf.inline_mods if o < pos < c]
        return mf.mod + names

    def _scan(self, mf):
        s = mf.src
        code = s.code
        for m in re.finditer(r"\bmod\s+(" + IDENT + r")\s*\{", code):
            o = m.end() - 1
            if not s.in_test(m.start()) and o in s.match:
                mf.inline_mods.append((o, s.match[o], m.group(1)))
        for m in re.finditer(r"\b(?:struct|enum|union|trait|type|fn|const|static|mod)\s+(?:r#)?(" + IDENT + r")"
                             r"|\bmacro_rules\s*!\s*(" + IDENT + ")", code):
            if not s.in_test(m.start()) and s.depth(m.start()) == 0:
                mf.defs.add(m.group(1) or m.group(2))
        use_spans = []
        for m in USE_RE.finditer(code):
            if s.in_test(m.start()):
                continue
            after = _skip_ws(code, m.end())
            if code.startswith("<", after):
                continue                              # `+ use<'a>` precise capturing
            semi = code.find(";", m.end())
            if semi < 0:
                continue
            use_spans.append((m.start(), semi))
            before = code[max(0, m.start() - 40):m.start()]
            is_pub = bool(re.search(r"\bpub\s*(?:\([^)]*\))?\s*$", before))
            toks = [(t.group(), t.start() + m.end()) for t in TOKEN_RE.finditer(code[m.end():semi])]
            scope = self.scope_at(mf, m.start())
            for segs, binding, off in parse_use_tree(toks):
                mf.uses.append((segs, binding, s.line(off), is_pub, scope))
        for m in PATH_RE.finditer(code):
            if s.in_test(m.start()) or any(a <= m.start() <= b for a, b in use_spans):
                continue
            segs = [m.group(1)] + [x for x in re.split(r"\s*::\s*", m.group(2).strip()) if x]
            segs = [x[2:] if x.startswith("r#") else x for x in segs]
            mf.inline.append((segs, s.line(m.start()), self.scope_at(mf, m.start())))

    def absolute(self, mf, segs, scope, aliases=None):
        """Absolute module path of a path written in `scope` of mf, or None (external)."""
        if not segs:
            return None
        first, rest = segs[0], list(segs[1:])
        if first in ("crate", "$crate"):
            return rest
        if first in ("self", "super"):
            cur = list(scope)
            while segs and segs[0] in ("self", "super"):
                if segs[0] == "super":
                    if not cur:
                        return None
                    cur = cur[:-1]
                segs = segs[1:]
            return cur + list(segs)
        if first == "::":
            return None
        if tuple(scope + [first]) in self.by_mod or any(n == first for _o, _c, n in mf.inline_mods):
            return list(scope) + list(segs)
        if aliases and first in aliases and aliases[first] is not None:
            return aliases[first] + rest
        return None

    def _bind(self, mf):
        pending = list(mf.uses)
        for _round in range(4):                       # aliases of aliases
            left = []
            for segs, binding, line, is_pub, scope in pending:
                path = self.absolute(mf, segs, scope, mf.bindings)
                if path is None:
                    left.append((segs, binding, line, is_pub, scope))
                    continue
                if binding is None:
                    mf.globs.append(path)
                elif binding != "_":
                    mf.bindings.setdefault(binding, path)
                mf.refs.append((path + (["*"] if binding is None else []), line, is_pub))
            if len(left) == len(pending):
                break
            pending = left
        for segs, line, scope in mf.inline:
            path = self.absolute(mf, segs, scope, mf.bindings)
            if path is not None:
                mf.refs.append((path, line, False))

    def file_of(self, mod):
        """Deepest existing file for a module path: (rel, remaining segments)."""
        for k in range(len(mod), -1, -1):
            rel = self.by_mod.get(tuple(mod[:k]))
            if rel is not None:
                return rel, list(mod[k:])
        return None, []

    def resolve(self, path, seen=None):
        """The file that defines what `path` names, following use/pub use chains
        (explicit bindings first, then globs that provide the name, then the first glob)."""
        seen = set() if seen is None else seen
        rel, rest = self.file_of(path)
        if rel is None or not rest or rest[0] == "*":
            return rel
        name = rest[0]
        mf = self.files[rel]
        if name in mf.defs or (rel, name) in seen:
            return rel
        seen.add((rel, name))
        if name in mf.bindings:
            return self.resolve(mf.bindings[name] + rest[1:], seen) or rel
        globs = [g for g in mf.globs if self.file_of(g)[0] is not None]
        for g in globs:
            if self.provides(g, name, set()):
                return self.resolve(g + rest, seen) or rel
        if globs:
            return self.resolve(globs[0] + rest, seen) or rel
        return rel

    def provides(self, glob, name, seen):
        """Whether the module `glob` defines or imports `name` (through its globs too)."""
        rel, rest = self.file_of(glob)
        if rel is None or rest or (rel, name) in seen:
            return False
        seen.add((rel, name))
        mf = self.files[rel]
        if name in mf.defs or name in mf.bindings:
            return True
        return any(self.provides(g, name, seen) for g in mf.globs)

    def _edges(self, mf):
        for path, line, is_pub in mf.refs:
            target = self.resolve(path)
            if target is None or target == mf.rel:
                continue
            tmod = self.files[target].mod
            if is_pub and len(tmod) > len(mf.mod) and tmod[:len(mf.mod)] == mf.mod:
                continue                              # a module root re-exporting its own
            key = (mf.rel, target)
            if key not in self.edges or line < self.edges[key]:
                self.edges[key] = line


def tarjan(nodes, succ):
    """Strongly connected components, each as a sorted list."""
    index, low, on, stack, comps = {}, {}, set(), [], []
    counter = [0]
    sys.setrecursionlimit(max(10000, sys.getrecursionlimit()))

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in succ.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            comps.append(sorted(comp))

    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return comps


# --------------------------------------------------------------------------------------
# Rule 6: engine crates.
# --------------------------------------------------------------------------------------

DEP_TABLES = ("dependencies", "dev-dependencies", "build-dependencies",
              "dev_dependencies", "build_dependencies")


def norm(name):
    return name.replace("-", "_")


def workspace_members(root):
    """(crate names, member dirs, workspace.dependencies) of the root Cargo.toml."""
    names, dirs, wdeps = {norm(n) for n in WORKSPACE_CRATES}, set(), {}
    try:
        with open(os.path.join(root, "Cargo.toml"), "rb") as f:
            top = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError):
        return names, dirs, wdeps
    ws = top.get("workspace", {})
    wdeps = ws.get("dependencies", {})
    members = list(ws.get("members", []))
    for pat in members:
        if pat.endswith("/*"):
            base = os.path.join(root, pat[:-2])
            cands = [os.path.join(pat[:-2], d) for d in sorted(os.listdir(base))] if os.path.isdir(base) else []
        else:
            cands = [pat]
        for c in cands:
            d = os.path.normpath(os.path.join(root, c))
            dirs.add(d)
            try:
                with open(os.path.join(d, "Cargo.toml"), "rb") as f:
                    pkg = tomllib.load(f).get("package", {}).get("name")
                if pkg:
                    names.add(norm(pkg))
            except (OSError, tomllib.TOMLDecodeError):
                pass
    return names, dirs, wdeps


def engine_violations(root):
    names, dirs, wdeps = workspace_members(root)
    out, notes = [], []
    for crate in ENGINE_CRATES:
        manifest = os.path.join(root, "crates", crate, "Cargo.toml")
        rel = os.path.relpath(manifest, root)
        try:
            with open(manifest, "rb") as f:
                doc = tomllib.load(f)
        except OSError:
            notes.append(f"note: {rel} not found, engine crate `{crate}` not checked")
            continue
        except tomllib.TOMLDecodeError as e:
            out.append(f"[rule 6] {rel}: cannot be parsed ({e})")
            continue
        tables = [(t, doc.get(t, {})) for t in DEP_TABLES]
        for cfg, tdoc in doc.get("target", {}).items():
            tables += [(f"target.{cfg}.{t}", tdoc.get(t, {})) for t in DEP_TABLES]
        for table, deps in tables:
            for key, spec in deps.items():
                hit = _workspace_dep(root, os.path.dirname(manifest), key, spec, names, dirs, wdeps)
                if hit:
                    out.append(f"[rule 6] {rel}: [{table}] `{key}` is the workspace crate `{hit}`")
    return out, notes


def _workspace_dep(root, crate_dir, key, spec, names, dirs, wdeps):
    name, path, base = key, None, crate_dir
    if isinstance(spec, dict):
        if spec.get("workspace") is True:
            wspec = wdeps.get(key, {})
            base = root
            if isinstance(wspec, dict):
                name = wspec.get("package", key)
                path = wspec.get("path")
        name = spec.get("package", name)
        path = spec.get("path", path)
    if norm(name) in names:
        return name
    if path is not None:
        d = os.path.normpath(os.path.join(base, path))
        if d in dirs or os.path.normpath(os.path.join(root, "crates")) == os.path.dirname(d):
            return os.path.relpath(d, root)
    return None


# --------------------------------------------------------------------------------------
# Driver.
# --------------------------------------------------------------------------------------

def find_root(arg):
    if arg:
        return os.path.abspath(arg)
    d = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    probe = d
    while True:
        if os.path.isfile(os.path.join(probe, "Cargo.toml")) and os.path.isdir(os.path.join(probe, "crates")):
            return probe
        parent = os.path.dirname(probe)
        if parent == probe:
            return d
        probe = parent


def rust_files(root, warnings):
    """Relative paths of every .rs file under crates/*/src, sorted."""
    out = []
    crates = os.path.join(root, "crates")
    if not os.path.isdir(crates):
        return out
    for crate in sorted(os.listdir(crates)):
        src = os.path.join(crates, crate, "src")
        if not os.path.isdir(src):
            continue
        for dirpath, dirnames, filenames in os.walk(src):
            dirnames.sort()
            for fn in sorted(filenames):
                if fn.endswith(".rs"):
                    out.append(os.path.relpath(os.path.join(dirpath, fn), root).replace(os.sep, "/"))
    return out


def unit_of(mod, graph):
    """Top-level folder/module of a module path, for the folder-level graph."""
    if not mod:
        return "lib.rs"
    rel = graph.by_mod.get((mod[0],), "")
    folder = os.path.isdir(os.path.join(graph.root, DOMAIN, mod[0]))
    return mod[0] + "/" if folder or rel.endswith("/mod.rs") else mod[0]


def short(rel):
    return rel[len(DOMAIN) + 1:] if rel.startswith(DOMAIN + "/") else rel


def main():
    ap = argparse.ArgumentParser(description="Structural checks of the autopark workspace (issue \"One house\").")
    ap.add_argument("--verbose", action="store_true", help="every fn over 100 lines and every file-level edge")
    ap.add_argument("--root", help="repository root (default: found from this script's path)")
    args = ap.parse_args()
    root = find_root(args.root)
    warnings, counts = [], {}
    out = []

    def violation(rule, text):
        counts[rule] = counts.get(rule, 0) + 1
        out.append(f"[rule {rule}] {text}")

    srcs = []
    for rel in rust_files(root, warnings):
        try:
            srcs.append(Source(root, rel))
        except OSError as e:                          # moved away while we read
            warnings.append(f"warning: {rel}: {e.strerror}")
    domain = [s for s in srcs if s.rel.startswith(DOMAIN + "/")]
    if not os.path.isdir(os.path.join(root, DOMAIN)):
        warnings.append(f"warning: {DOMAIN} not found under {root}")

    # 1. top-level files of the domain crate
    top = [s.rel for s in domain if "/" not in s.rel[len(DOMAIN) + 1:] and not s.rel.endswith("/lib.rs")]
    if len(top) > MAX_TOP_LEVEL_FILES:
        names = ", ".join(os.path.basename(t) for t in top)
        violation(1, f"{DOMAIN}: {len(top)} top-level .rs files besides lib.rs (max {MAX_TOP_LEVEL_FILES}): {names}")

    # 2. file length
    for s in sorted(srcs, key=lambda s: -s.lines):
        if s.lines > MAX_FILE_LINES:
            violation(2, f"{s.rel}: {s.lines} lines (max {MAX_FILE_LINES})")

    # 3. function length
    verbose_fns = []
    for s in srcs:
        for name, a, b, test in functions(s):
            n = b - a + 1
            tag = " (test)" if test else ""
            if n > MAX_FN_LINES:
                violation(3, f"{s.rel}:{a}-{b}: fn {name} is {n} lines (max {MAX_FN_LINES}){tag}")
            if n > VERBOSE_FN_LINES:
                verbose_fns.append((n, f"  {n:4} lines  {s.rel}:{a}-{b}  fn {name}{tag}"))

    # 4. file access in the domain
    for s in domain:
        if s.rel.startswith(f"{DOMAIN}/{IO_DIR}/"):
            continue
        for ln, snippet, test in fs_uses(s):
            violation(4, f"{s.rel}:{ln}: file access `{snippet}` outside {DOMAIN}/{IO_DIR}/" + (" (test)" if test else ""))

    # 5. module cycles
    graph = ModuleGraph(root, domain)
    succ = {}
    for (a, b) in graph.edges:
        succ.setdefault(a, set()).add(b)
    succ = {k: sorted(v) for k, v in succ.items()}
    for comp in tarjan(graph.files.keys(), succ):
        if len(comp) < 2:
            continue
        names = [short(c) for c in comp]
        if len(comp) == 2:
            violation(5, f"module cycle: {names[0]} <-> {names[1]}")
        else:
            mutual = [f"{short(a)} <-> {short(b)}" for (a, b) in sorted(graph.edges)
                      if a < b and a in comp and b in comp and (b, a) in graph.edges]
            violation(5, f"module cycle of {len(comp)} files: {', '.join(names)}"
                      + (f" (mutual: {'; '.join(mutual)})" if mutual else ""))
        for (a, b), ln in sorted(graph.edges.items()):
            if a in comp and b in comp:
                out.append(f"    {short(a)} -> {short(b)}  ({short(a)}:{ln})")

    # 6. engine crates
    eng, notes = engine_violations(root)
    for line in eng:
        counts[6] = counts.get(6, 0) + 1
        out.append(line)
    warnings += notes

    for line in out:
        print(line)

    # folder-level graph, information only
    fsucc, fex = {}, {}
    for (a, b), ln in graph.edges.items():
        ua, ub = unit_of(graph.files[a].mod, graph), unit_of(graph.files[b].mod, graph)
        if ua != ub:
            fsucc.setdefault(ua, set()).add(ub)
            fex.setdefault((ua, ub), f"{short(a)}:{ln}")
    units = sorted({unit_of(mf.mod, graph) for mf in graph.files.values()})
    print("folder-level (informational):")
    for u in units:
        if fsucc.get(u):
            print(f"  {u} -> " + ", ".join(sorted(fsucc[u])))
    fcycles = [c for c in tarjan(units, {k: sorted(v) for k, v in fsucc.items()}) if len(c) > 1]
    for c in fcycles:
        print(f"  folder-level cycle ({len(c)}): " + ", ".join(c))
        if args.verbose:
            for (ua, ub), ex in sorted(fex.items()):
                if ua in c and ub in c:
                    print(f"      {ua} -> {ub}  ({ex})")
    if not fcycles:
        print("  no folder-level cycles")

    if args.verbose:
        print(f"functions over {VERBOSE_FN_LINES} lines:")
        for _n, line in sorted(verbose_fns, key=lambda t: -t[0]):
            print(line)
        print(f"file-level edges ({len(graph.edges)}):")
        for (a, b), ln in sorted(graph.edges.items()):
            print(f"  {short(a)} -> {short(b)}  ({short(a)}:{ln})")

    for w in warnings:
        print(w)
    total = sum(counts.values())
    per = ", ".join(f"rule {r}: {counts.get(r, 0)}" for r in range(1, 7))
    print(f"{total} violation{'s' if total != 1 else ''} ({per}); "
          f"{len(srcs)} files, {len(graph.files)} in the module graph, {len(graph.edges)} edges")
    return 1 if total else 0


if __name__ == "__main__":
    sys.exit(main())
