#!/usr/bin/env python3
"""Embeds the GLSL files of src/gl/shaders into C, generates the shared tables
for GLSL, and checks the shaders.

  embed_shaders.py tables --out tables.glsl TABLE_HEADER...
      Reads the X-macro tables of include/dropref/dr_tables.h and
      src/gl/pipeline_permutations.h and writes them as GLSL #defines
      (tables.glsl, the first part of every stage): DR_EFFECT_<NAME> and
      the pipeline permutations default to 0 when the host does not define
      them; DR_TERM_<NAME>, DR_<LIMIT>, PL_TARGET_<NAME> and PL_ALPHA_<ALPHA>
      are the C values.

  embed_shaders.py embed --c OUT.c --h OUT.h [--kernel KERNEL]... FILE...
      Writes `const char gl_src_<name>[]` for every file (optics.glsl ->
      gl_src_optics, droplet.frag -> gl_src_droplet_frag, the kernel
      src/optics/kernels/entry.h -> "kernels/entry.h", gl_src_kernels_entry_h),
      a table looked up by file name (gl_shader_source_find) and the core
      parts every stage starts with, in order (gl_core_parts). A kernel is
      C and GLSL at once (src/optics/kernels/lang.h): embedded with its
      #include lines commented out (the core order puts every kernel after
      the ones it includes; the --kernel options give that order).

  embed_shaders.py check --validator GLSLANG --stamp STAMP --work DIR
                         --tables TABLE_HEADER... [--kernel KERNEL]... FILE...
      Assembles every stage file exactly as the host does (gl_shader.c):
          #version <V> core, the permutation #defines, then the core parts
          tables.glsl, common.glsl, the kernels, optics.glsl, then the
          libraries the stage names on a "// @libraries: a.glsl b.glsl"
          line, the stage file,
      each part preceded by "#line <line> <part number>", and runs
      glslangValidator on it. V is the lowest version the host compiles
      with: 400 (an OpenGL 4.0 context), 430 for compute stages. The
      permutations come from the tables: every effect and switch on (a
      multi-valued permutation once with each of its values, so every value
      is checked), and every one off. Every other .glsl library is also
      checked on its own (the core, the libraries its own @libraries line
      names, the library and an empty main, as a fragment shader). A failure prints glslang's messages with the part
      numbers mapped back to file names and exits 1; success writes STAMP.

Standard library only: the build runs it with the system python3.
"""
import argparse
import os
import re
import subprocess
import sys

# The core parts, around the kernels: every stage starts with
# tables.glsl, common.glsl, the kernels in order, optics.glsl.
CORE_BEFORE_KERNELS = ["tables.glsl", "common.glsl"]
CORE_AFTER_KERNELS = ["optics.glsl"]
KERNEL_PREFIX = "kernels/"
INCLUDE_RE = re.compile(r"^(\s*#\s*include\b.*)$", re.MULTILINE)
# The lowest #version the host assembles a stage with (gl_shader.c takes the
# context's; gl_context.c accepts OpenGL 4.0): what the check compiles.
GLSL_VERSION = {"comp": 430}
GLSL_VERSION_DEFAULT = 400
STAGE_SUFFIXES = {".vert": "vert", ".tesc": "tesc", ".tese": "tese",
                  ".geom": "geom", ".frag": "frag", ".comp": "comp"}
LIBRARIES_RE = re.compile(r"^\s*//\s*@libraries:\s*(.*)$", re.MULTILINE)


CONSTANT_RE = re.compile(r"^#define\s+(DR_\w+)\s+([0-9]+\.[0-9]+)\s*$")
TABLE_RE = re.compile(r"^#define\s+(\w+)\(X\)\s*\\?\s*$")
ROW_RE = re.compile(r"^\s*X\(([^()]*)\)\s*\\?\s*$")


def read_tables(paths):
    """{table name: [row argument lists]} from the X-macro headers: a table
    starts at "#define NAME(X) \\" and runs over the continued lines, one
    "X(a, b, ...)" row each."""
    tables = {}
    for path in paths:
        current = None
        for line in read_text(path).splitlines():
            continued = line.rstrip().endswith("\\")
            c = CONSTANT_RE.match(line)
            if c:
                tables.setdefault("constants", []).append([c.group(1), c.group(2)])
            m = TABLE_RE.match(line)
            if m:
                current = tables.setdefault(m.group(1), [])
            elif current is not None:
                r = ROW_RE.match(line)
                if not r:
                    sys.exit("embed_shaders.py: %s: a row of a table must read X(...): %r"
                             % (path, line))
                current.append([a.strip() for a in r.group(1).split(",")])
            if not continued:
                current = None
    for name in ("DR_EFFECT_TABLE", "DR_TERM_TABLE", "DR_LIMIT_TABLE", "DR_GL_TARGET_TABLE",
                 "PL_PERMUTATION_TABLE"):
        if not tables.get(name):
            sys.exit("embed_shaders.py: no rows for %s in %s" % (name, " ".join(paths)))
    return tables


def permutation_defines(tables):
    """The check's permutations: (switches, [(name, [values])])."""
    switches = ["DR_EFFECT_" + row[0] for row in tables["DR_EFFECT_TABLE"]]
    multi = []
    for name, values in tables["PL_PERMUTATION_TABLE"]:
        count = int(values)
        if count == 2:
            switches.append(name)
        else:
            multi.append((name, [str(v) for v in range(count)]))
    return switches, multi


def tables_glsl(args):
    t = read_tables(args.tables)
    out = ["// tables.glsl — generated by src/gl/embed_shaders.py from %s; do not edit."
           % " and ".join(os.path.basename(p) for p in args.tables),
           "// The C side expands the same X-macro rows.", "",
           "// Effects: 1 when the host compiled the permutation with the effect on."]
    for name, _key, _bit in t["DR_EFFECT_TABLE"]:
        out += ["#ifndef DR_EFFECT_%s" % name, "#define DR_EFFECT_%s 0" % name, "#endif"]
    out += ["", "// Pipeline permutations (src/gl/pipeline_permutations.h), 0 when absent."]
    for name, _values in t["PL_PERMUTATION_TABLE"]:
        out += ["#ifndef %s" % name, "#define %s 0" % name, "#endif"]
    out += ["", "// Constants."]
    for name, value in t.get("constants", []):
        out.append("const float %s = %s;" % (name, value))
    out += ["", "// Term layers, in channel order."]
    for index, (name, _layer) in enumerate(t["DR_TERM_TABLE"]):
        out.append("#define DR_TERM_%s %d" % (name, index))
    out.append("#define DR_TERM_COUNT %d" % len(t["DR_TERM_TABLE"]))
    out += ["", "// Limits."]
    for name, value in t["DR_LIMIT_TABLE"]:
        out.append("#define DR_%s %s" % (name, value if not value.startswith("-") else "(%s)" % value))
    out += ["", "// The colour targets of a droplet layer (output locations)."]
    for name, index, alpha in t["DR_GL_TARGET_TABLE"]:
        out.append("#define PL_TARGET_%s %s" % (name, index))
    for name, index, alpha in t["DR_GL_TARGET_TABLE"]:
        out.append("#define PL_ALPHA_%s %s" % (alpha, index))
    out.append("#define PL_TARGET_COUNT %d" % len(t["DR_GL_TARGET_TABLE"]))
    write_atomic(args.out, "\n".join(out) + "\n")


def c_name(file_name):
    stem, ext = os.path.splitext(file_name)
    base = stem if ext == ".glsl" else stem + "_" + ext[1:]
    return "gl_src_" + re.sub(r"[^A-Za-z0-9_]", "_", base)


def byte_literal(b):
    # Bytes above 127 (UTF-8 in comments) as character constants: they fit a
    # char whether char is signed or not, so no -Woverflow either way.
    return "%d" % b if b < 128 else "'\\x%02x'" % b


def read_text(path):
    with open(path, "r", encoding="utf-8") as f:
        return f.read()


def kernel_name(path):
    return KERNEL_PREFIX + os.path.basename(path)


def kernel_glsl(path):
    """A kernel's text as GLSL: its #include lines commented out, so the
    line numbers stay those of the file."""
    return INCLUDE_RE.sub(lambda m: "// " + m.group(1).strip() + " (C only)", read_text(path))


def core_parts(kernels):
    return CORE_BEFORE_KERNELS + [kernel_name(k) for k in kernels] + CORE_AFTER_KERNELS


def write_atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def embed(args):
    # (name, path, text) of every file: the shader files by base name, the kernels
    # as kernels/<base name>, their #include lines commented out.
    files = [(os.path.basename(p), p, read_text(p)) for p in args.files]
    files += [(kernel_name(p), p, kernel_glsl(p)) for p in args.kernel]
    seen = {}
    for name, path, _ in files:
        if c_name(name) in seen:
            sys.exit("embed_shaders.py: %s and %s both map to %s"
                     % (seen[c_name(name)], path, c_name(name)))
        seen[c_name(name)] = path
    core = core_parts(args.kernel)
    for name in core:
        if not any(f[0] == name for f in files):
            sys.exit("embed_shaders.py embed: the core part %s is not among the files" % name)
    header = os.path.basename(args.h)
    guard = re.sub(r"[^A-Za-z0-9]", "_", header).upper()
    h = ["/* %s — generated by src/gl/embed_shaders.py from src/gl/shaders and "
         "src/optics/kernels; do not edit. */" % header,
         "#ifndef DROPREF_GEN_%s" % guard, "#define DROPREF_GEN_%s" % guard, "",
         "typedef struct gl_embedded_shader {",
         "    const char *name; /* file name, e.g. \"optics.glsl\", \"kernels/entry.h\" */",
         "    const char *text; /* its contents, NUL-terminated */",
         "} gl_embedded_shader;", ""]
    for name, _, _ in files:
        h.append("extern const char %s[]; /* %s */" % (c_name(name), name))
    h += ["", "extern const gl_embedded_shader gl_shader_sources[];",
          "extern const int gl_shader_source_count;", "",
          "/* The parts every stage starts with, in order: tables.glsl, common.glsl,",
          " * the kernels, optics.glsl. */",
          "extern const char *const gl_core_parts[];",
          "enum { GL_CORE_PART_COUNT = %d };" % len(core), "",
          "/* The text of an embedded file by its name; NULL when not embedded. */",
          "const char *gl_shader_source_find(const char *file_name);", "", "#endif", ""]
    c = ["/* %s — generated by src/gl/embed_shaders.py; do not edit. */"
         % os.path.basename(args.c),
         "#include \"%s\"" % header, "", "#include <string.h>", ""]
    for name, _, text in files:
        data = text.encode("utf-8")
        # Byte arrays, not string literals: no length limit (-Woverlength-strings).
        c.append("const char %s[] = {" % c_name(name))
        for i in range(0, len(data), 16):
            c.append("    " + ", ".join(byte_literal(b) for b in data[i:i + 16]) + ",")
        c.append("    0};")
        c.append("")
    c.append("const gl_embedded_shader gl_shader_sources[] = {")
    for name, _, _ in files:
        c.append("    {\"%s\", %s}," % (name, c_name(name)))
    if not files:
        c.append("    {0, 0},")
    c += ["};", "const int gl_shader_source_count = %d;" % len(files), "",
          "const char *const gl_core_parts[] = {"]
    c += ["    \"%s\"," % name for name in core]
    c += ["};", "",
          "const char *gl_shader_source_find(const char *file_name)", "{",
          "    if (!file_name)", "        return NULL;",
          "    for (int i = 0; i < gl_shader_source_count; i++)",
          "        if (strcmp(gl_shader_sources[i].name, file_name) == 0)",
          "            return gl_shader_sources[i].text;",
          "    return NULL;", "}", ""]
    write_atomic(args.h, "\n".join(h))
    write_atomic(args.c, "\n".join(c))


def stage_libraries(stage_text):
    m = LIBRARIES_RE.search(stage_text)
    return m.group(1).split() if m else []


def assemble(parts, defines, version):
    """parts: [(name, text)]. Returns the text gl_stage_assemble builds and
    the first line (of the assembled text) of every part."""
    out = ["#version %d core\n" % version]
    for d in defines:
        if "=" in d:
            k, v = d.split("=", 1)
            out.append("#define %s %s\n" % (k, v))
        else:
            out.append("#define %s 1\n" % d)
    line = 1 + len(defines)
    first_lines = []
    for i, (_, text) in enumerate(parts):
        # Natural numbering kept; only the source string number changes.
        out.append("#line %d %d\n" % (line + 2, i + 1))
        line += 1
        first_lines.append(line + 1)
        body = text if text.endswith("\n") else text + "\n"
        out.append(body)
        line += body.count("\n")
    return "".join(out), first_lines


LOCATION_RE = re.compile(r"^((?:ERROR|WARNING): )(\d+):(\d+):", re.MULTILINE)


def map_messages(output, parts, first_lines):
    def repl(m):
        line = int(m.group(3))
        for (name, _), first in reversed(list(zip(parts, first_lines))):
            if line >= first:
                return "%s%s:%d:" % (m.group(1), name, line - first + 1)
        return "%s<version and defines>:%d:" % (m.group(1), line)
    return LOCATION_RE.sub(repl, output)


def check(args):
    by_name = {}
    for p in args.files:
        by_name[os.path.basename(p)] = p
    for lib in CORE_BEFORE_KERNELS + CORE_AFTER_KERNELS:
        if lib not in by_name:
            sys.exit("embed_shaders.py check: %s is not among the shader files" % lib)
    texts = {name: read_text(path) for name, path in by_name.items()}
    kernel_texts = {kernel_name(k): kernel_glsl(k) for k in args.kernel}
    core = [(part, texts[part] if part in texts else kernel_texts[part])
            for part in core_parts(args.kernel)]
    single, multi = permutation_defines(read_tables(args.tables))
    # Every define on, once per value of each multi-valued define (one at a
    # time, the others at their first value), then every define off.
    permutations = []
    variants = [[]] if not multi else []
    for i, (name, values) in enumerate(multi):
        for v in values if i == 0 else values[1:]:
            variants.append([(n, v if n == name else vs[0]) for n, vs in multi])
    for variant in variants:
        label = "all on" + "".join(", %s=%s" % nv for nv in variant)
        permutations.append((label, single + ["%s=%s" % nv for nv in variant]))
    permutations.append(("all off", []))
    os.makedirs(args.work, exist_ok=True)

    jobs = []  # (label, stage suffix, parts)
    for name in by_name:
        ext = os.path.splitext(name)[1]
        if ext in STAGE_SUFFIXES:
            parts = list(core)
            for lib in stage_libraries(texts[name]):
                if lib not in texts:
                    sys.exit("embed_shaders.py check: %s: @libraries names %s, "
                             "which is not among the shader files" % (by_name[name], lib))
                parts.append((lib, texts[lib]))
            parts.append((name, texts[name]))
            jobs.append((name, STAGE_SUFFIXES[ext], parts))
        elif ext == ".glsl" and name not in CORE_BEFORE_KERNELS + CORE_AFTER_KERNELS:
            # A library names the libraries it builds on the same way; a
            # stage using it names those too, before it.
            deps = [(lib, texts[lib]) for lib in stage_libraries(texts[name])]
            stub = ("<empty main for %s>" % name, "void main() {}\n")
            jobs.append((name + " (alone)", "frag", core + deps + [(name, texts[name]), stub]))
        elif ext != ".glsl":
            sys.exit("embed_shaders.py check: %s: unknown shader suffix %s"
                     % (by_name[name], ext))
    failures = []
    for label, suffix, parts in jobs:
        version = GLSL_VERSION.get(suffix, GLSL_VERSION_DEFAULT)
        for index, (perm_name, defines) in enumerate(permutations):
            text, first_lines = assemble(parts, defines, version)
            safe = re.sub(r"[^A-Za-z0-9_.]", "_", label)
            path = os.path.join(args.work, "%s.%d.%s" % (safe, index, suffix))
            write_atomic(path, text)
            proc = subprocess.run([args.validator, "-S", suffix, path],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  universal_newlines=True)
            if proc.returncode != 0:
                failures.append("%s (#version %d core, %s, assembled in %s):\n%s" % (
                    label, version, perm_name, path,
                    map_messages(proc.stdout.strip(), parts, first_lines)))
    if failures:
        sys.stderr.write("GLSL check failed (glslangValidator):\n\n" +
                         "\n\n".join(failures) + "\n")
        sys.exit(1)
    write_atomic(args.stamp, "checked %d shader assemblies x %d permutations\n"
                 % (len(jobs), len(permutations)))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="mode")
    e = sub.add_parser("embed")
    e.add_argument("--c", required=True)
    e.add_argument("--h", required=True)
    e.add_argument("--kernel", action="append", default=[],
                   help="a kernel of src/optics/kernels, in core order (repeat for each)")
    e.add_argument("files", nargs="*")
    k = sub.add_parser("check")
    k.add_argument("--validator", required=True)
    k.add_argument("--stamp", required=True)
    k.add_argument("--work", required=True)
    k.add_argument("--tables", action="append", required=True,
                   help="an X-macro table header (repeat for each)")
    k.add_argument("--kernel", action="append", default=[],
                   help="a kernel of src/optics/kernels, in core order (repeat for each)")
    k.add_argument("files", nargs="*")
    t = sub.add_parser("tables")
    t.add_argument("--out", required=True)
    t.add_argument("tables", nargs="+")
    args = ap.parse_args()
    if args.mode == "embed":
        embed(args)
    elif args.mode == "check":
        check(args)
    elif args.mode == "tables":
        tables_glsl(args)
    else:
        ap.error("mode must be embed or check")


if __name__ == "__main__":
    main()
