#!/usr/bin/env python3
"""Write the wire shapes of LCM types as a C++ header, from their .lcm files.

lcm-gen's C++ decoder trusts the lengths it reads: it resizes an array to its length before
reading one element and reads a string of whatever length it finds. world/bus/wire_shape.cpp
checks the bytes first, field by field, by the shapes this script writes (swarmbuild::WireStruct,
declared in world/bus/wire_shape.hpp), so that the shapes never drift from the .lcm files.

    python3 scripts/generate_wire_shapes.py --output OUT.hpp FILE.lcm...

The build runs it (lcmtypes/CMakeLists.txt); the header lands in the build tree, never in git.
It understands the part of the LCM grammar that swarmbuild's types use, and fails (exit status
1, one line `FILE:LINE: error: ...` on stderr, no header written) on anything else:
  - `package NAME;` (dotted names allowed), then one or more `struct NAME { ... }`;
  - fields `TYPE NAME;` (several names per line allowed, comma-separated) with TYPE one of
    int8_t int16_t int32_t int64_t float double boolean byte string, or a struct of the files
    given (NAME for the same package, PACKAGE.NAME otherwise);
  - one-dimensional arrays: fixed `double expected[3]`, or variable `site_t sites[num_sites]`
    sized by an earlier scalar int8_t/int16_t/int32_t/int64_t field of the same struct;
  - `const TYPE NAME = VALUE, ...;` (no bytes on the wire: checked and skipped);
  - `//` and `/* */` comments.
Not understood: multi-dimensional arrays, enums, recursive types, variable arrays of an element
that encodes to no bytes (their length could not be checked against the bytes).

Standard library only; the output depends only on the files' text (not on their paths).
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import textwrap
from dataclasses import dataclass, field

# The header that declares swarmbuild::WireField and swarmbuild::WireStruct.
VOCABULARY_HEADER = "world/bus/wire_shape.hpp"

# Bytes on the wire of each fixed-size primitive (LCM: big-endian, packed).
PRIMITIVE_BYTES = {
    "int8_t": 1,
    "int16_t": 2,
    "int32_t": 4,
    "int64_t": 8,
    "float": 4,
    "double": 8,
    "boolean": 1,
    "byte": 1,
}
# The types an array length may be read from (as lcm-gen allows).
COUNT_TYPES = {"int8_t", "int16_t", "int32_t", "int64_t"}
STRING = "string"
INT32_MAX = 2**31 - 1
# Smallest string on the wire: int32 length, then the NUL.
STRING_MIN_BYTES = 5

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
TOKEN_RE = re.compile(
    r"""
    (?P<number>[-+]?(?:0[xX][0-9a-fA-F]+|(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?))
  | (?P<name>%s(?:\.%s)*)
  | (?P<punct>[{}\[\];,=])
    """
    % (IDENT, IDENT),
    re.VERBOSE,
)


class LcmError(Exception):
    """A construct the generator does not understand, at a file and line."""

    def __init__(self, path: str, line: int, message: str):
        super().__init__(f"{path}:{line}: error: {message}")


@dataclass
class Token:
    kind: str  # number, name, punct, end
    text: str
    line: int


@dataclass
class Member:
    type_name: str  # a primitive, or the full name of a struct ("pkg.name_t")
    name: str
    line: int
    fixed_length: int | None = None  # double expected[3]
    length_from: str | None = None  # site_t sites[num_sites]


@dataclass
class Struct:
    package: str
    name: str
    path: str
    line: int
    members: list[Member] = field(default_factory=list)

    @property
    def full_name(self) -> str:
        return f"{self.package}.{self.name}"


def tokenize(path: str, text: str) -> list[Token]:
    tokens: list[Token] = []
    pos, line = 0, 1
    while pos < len(text):
        c = text[pos]
        if c == "\n":
            line += 1
            pos += 1
        elif c.isspace():
            pos += 1
        elif text.startswith("//", pos):
            end = text.find("\n", pos)
            pos = len(text) if end < 0 else end
        elif text.startswith("/*", pos):
            end = text.find("*/", pos + 2)
            if end < 0:
                raise LcmError(path, line, "comment opened with /* is never closed")
            line += text.count("\n", pos, end)
            pos = end + 2
        else:
            m = TOKEN_RE.match(text, pos)
            if not m:
                raise LcmError(path, line, f"unexpected character {c!r}")
            tokens.append(Token(m.lastgroup or "", m.group(), line))
            pos = m.end()
    tokens.append(Token("end", "end of file", line))
    return tokens


class Parser:
    """Recursive descent over one file's tokens."""

    def __init__(self, path: str, text: str):
        self.path = path
        self.tokens = tokenize(path, text)
        self.at = 0

    def peek(self) -> Token:
        return self.tokens[self.at]

    def error(self, message: str, token: Token | None = None) -> LcmError:
        return LcmError(self.path, (token or self.peek()).line, message)

    def take(self) -> Token:
        t = self.tokens[self.at]
        if t.kind != "end":
            self.at += 1
        return t

    def expect(self, text: str, what: str) -> Token:
        t = self.peek()
        if t.text != text or t.kind not in ("punct", "name"):
            # On the line of what came before: a missing ';' belongs to the line it ends.
            before = self.tokens[self.at - 1] if self.at > 0 else t
            raise self.error(f"expected {what}, found {t.text!r}", before)
        return self.take()

    def name(self, what: str, dotted: bool = False) -> Token:
        t = self.peek()
        if t.kind != "name" or (not dotted and "." in t.text):
            raise self.error(f"expected {what}, found {t.text!r}")
        return self.take()

    def parse(self) -> list[Struct]:
        t = self.peek()
        if t.text != "package":
            raise self.error(f"expected `package NAME;` first, found {t.text!r}")
        self.take()
        package = self.name("a package name", dotted=True).text
        self.expect(";", "';' after the package name")
        structs = []
        while self.peek().kind != "end":
            t = self.peek()
            if t.text == "enum":
                raise self.error("enums are not supported: use an int8_t field and constants")
            if t.text != "struct":
                raise self.error(f"expected `struct NAME {{ ... }}`, found {t.text!r}")
            structs.append(self.parse_struct(package))
        if not structs:
            raise self.error("no struct in the file")
        return structs

    def parse_struct(self, package: str) -> Struct:
        start = self.take()
        s = Struct(package, self.name("a struct name").text, self.path, start.line)
        self.expect("{", f"'{{' after struct {s.name}")
        names: dict[str, int] = {}
        while self.peek().text != "}":
            t = self.peek()
            if t.kind == "end":
                raise self.error(f"struct {s.name} (line {s.line}) is never closed with '}}'")
            if t.text == "const":
                self.parse_const(names)
            else:
                self.parse_members(s, names)
        self.take()
        return s

    def declare(self, names: dict[str, int], token: Token) -> None:
        if token.text in names:
            raise self.error(f"{token.text} is declared twice (first on line "
                             f"{names[token.text]})", token)
        names[token.text] = token.line

    def parse_const(self, names: dict[str, int]) -> None:
        self.take()
        t = self.name("a constant's type")
        if t.text not in PRIMITIVE_BYTES or t.text in ("boolean", "byte"):
            raise self.error(f"constant of type {t.text}: expected an integer, float or double",
                             t)
        while True:
            self.declare(names, self.name("a constant's name"))
            self.expect("=", "'=' and a value")
            value = self.take()
            if value.kind != "number":
                raise self.error(f"constant value {value.text!r}: expected a number", value)
            if self.peek().text != ",":
                break
            self.take()
        self.expect(";", "';' after the constant")

    def parse_members(self, s: Struct, names: dict[str, int]) -> None:
        type_token = self.name("a field type", dotted=True)
        type_name = type_token.text
        if type_name not in PRIMITIVE_BYTES and type_name != STRING and "." not in type_name:
            type_name = f"{s.package}.{type_name}"
        while True:
            name = self.name("a field name")
            self.declare(names, name)
            m = Member(type_name, name.text, name.line)
            if self.peek().text == "[":
                self.take()
                dim = self.take()
                if dim.kind == "number":
                    if not re.fullmatch(r"\d+", dim.text) or not 1 <= int(dim.text) <= INT32_MAX:
                        raise self.error(f"array size {dim.text}: expected an integer from 1 to "
                                         f"{INT32_MAX}", dim)
                    m.fixed_length = int(dim.text)
                elif dim.kind == "name" and "." not in dim.text:
                    m.length_from = dim.text
                else:
                    raise self.error(f"array size {dim.text!r}: expected a number or the name "
                                     "of an earlier integer field", dim)
                self.expect("]", "']' after the array size")
                if self.peek().text == "[":
                    raise self.error(f"{name.text}: multi-dimensional arrays are not supported "
                                     "(use an array of a struct)")
            s.members.append(m)
            if self.peek().text != ",":
                break
            self.take()
        self.expect(";", f"';' after field {s.members[-1].name}")


@dataclass
class Shape:
    """What the C++ header says about one struct."""

    struct: Struct
    fields: list[dict] = field(default_factory=list)
    min_bytes: int = 0
    fixed_bytes: int | None = 0
    counts: int = 0


def shapes_of(structs: list[Struct]) -> list[Shape]:
    """The shapes in dependency order (a struct after the structs it holds)."""
    by_name: dict[str, Struct] = {}
    for s in structs:
        if s.full_name in by_name:
            first = by_name[s.full_name]
            raise LcmError(s.path, s.line, f"struct {s.full_name} is also defined at "
                           f"{first.path}:{first.line}")
        by_name[s.full_name] = s

    done: dict[str, Shape] = {}
    order: list[Shape] = []

    def visit(s: Struct, stack: list[str]) -> Shape:
        if s.full_name in done:
            return done[s.full_name]
        shape = Shape(s)
        members = {m.name: m for m in s.members}
        count_index: dict[str, int] = {}
        # Fields that size an array are kCount fields, each with a slot of its own.
        for m in s.members:
            if m.length_from is None:
                continue
            src = members.get(m.length_from)
            if src is None or s.members.index(src) > s.members.index(m):
                raise LcmError(s.path, m.line, f"{m.name}[{m.length_from}]: the length must be "
                               "an integer field declared earlier in the struct")
            if src.type_name not in COUNT_TYPES or src.fixed_length or src.length_from:
                raise LcmError(s.path, m.line, f"{m.name}[{m.length_from}]: {m.length_from} is "
                               "not a scalar int8_t, int16_t, int32_t or int64_t")
            count_index.setdefault(src.name, len(count_index))
        shape.counts = len(count_index)
        for m in s.members:
            f: dict = {"name": m.name, "line": m.line}
            if m.type_name in PRIMITIVE_BYTES:
                width = PRIMITIVE_BYTES[m.type_name]
                f.update(kind="kBytes", bytes=width, element_min=width)
                if m.name in count_index:
                    f.update(kind="kCount", count_index=count_index[m.name])
                element_fixed: int | None = width
                what = m.type_name
            elif m.type_name == STRING:
                f.update(kind="kString", element_min=STRING_MIN_BYTES)
                element_fixed = None
                what = STRING
            else:
                inner = by_name.get(m.type_name)
                if inner is None:
                    raise LcmError(s.path, m.line, f"{m.name}: unknown type {m.type_name} (not a "
                                   "primitive, nor a struct of the .lcm files given)")
                if inner.full_name in stack:
                    cycle = " -> ".join(stack[stack.index(inner.full_name):] + [inner.full_name])
                    raise LcmError(s.path, m.line, f"{m.name}: recursive types are not "
                                   f"supported ({cycle})")
                sub = visit(inner, stack + [inner.full_name])
                element_fixed = sub.fixed_bytes
                what = inner.name
                if sub.fixed_bytes is not None:
                    f.update(kind="kBytes", bytes=sub.fixed_bytes, element_min=sub.fixed_bytes)
                else:
                    f.update(kind="kStruct", shape=sub, element_min=sub.min_bytes)
            if m.length_from is not None:
                if f["element_min"] == 0:
                    raise LcmError(s.path, m.line, f"{m.name}: a variable array of {what}, which "
                                   "encodes to no bytes: its length could not be checked")
                f["length_from"] = count_index[m.length_from]
                shape.fixed_bytes = None
            else:
                length = m.fixed_length or 1
                if length > 1:
                    f["length"] = length
                shape.min_bytes += f["element_min"] * length
                if element_fixed is None:
                    shape.fixed_bytes = None
                elif shape.fixed_bytes is not None:
                    shape.fixed_bytes += element_fixed * length
            if shape.min_bytes > INT32_MAX:
                raise LcmError(s.path, m.line, f"{m.name}: struct {s.name} would encode to more "
                               f"than {INT32_MAX} bytes")
            shape.fields.append(f)
        done[s.full_name] = shape
        order.append(shape)
        return shape

    for s in structs:
        visit(s, [s.full_name])
    return order


def cpp_name(package: str) -> str:
    return package.replace(".", "::")


def field_initializer(f: dict, package: str) -> str:
    parts = [f'.name = "{f["name"]}"', f".kind = swarmbuild::WireField::Kind::{f['kind']}"]
    for key, member in (("bytes", "bytes"), ("length", "length"), ("length_from", "lengthFrom"),
                        ("count_index", "countIndex")):
        if key in f:
            parts.append(f".{member} = {f[key]}")
    if "shape" in f:
        inner = f["shape"].struct
        scope = "" if inner.package == package else f"::{cpp_name(inner.package)}::wire_shapes::"
        parts.append(f".shape = &{scope}{inner.name}_shape")
    return "{" + ", ".join(parts) + "}"


def header(shapes: list[Shape], sources: list[str]) -> str:
    out = textwrap.wrap("Generated by scripts/generate_wire_shapes.py from "
                        + ", ".join(sorted(sources)) + ". Do not edit: edit the .lcm files.",
                        width=97, initial_indent="// ", subsequent_indent="// ",
                        break_on_hyphens=False)
    out += [
        "// The wire shape of each struct (swarmbuild::WireStruct, world/bus/wire_shape.hpp), in",
        "// the order of its fields, and WireShapeOf<T>::kShape for each lcm-gen type T.",
        "#pragma once",
        "",
        f'#include "{VOCABULARY_HEADER}"',
        "",
    ]
    out += [f"#include <{s.struct.package.replace('.', '/')}/{s.struct.name}.hpp>"
            for s in sorted(shapes, key=lambda x: (x.struct.package, x.struct.name))]
    out += ["", "#include <cstdint>", "#include <string_view>", "#include <utility>"]
    packages = sorted({s.struct.package for s in shapes})
    for package in packages:
        out += [
            "",
            f"namespace {cpp_name(package)} {{",
            "",
            f'/// The package of these types: LCM names them "{package}." + T::getTypeName().',
            f'inline constexpr std::string_view kLcmPackage = "{package}";',
            "",
            "/// The wire shape of an lcm-gen type: WireShapeOf<T>::kShape.",
            "template <class T>",
            "struct WireShapeOf;",
            "",
            f"}}  // namespace {cpp_name(package)}",
        ]
    # The shapes in dependency order, so that a shape only points to shapes defined above it.
    open_package = None
    for s in shapes:
        package, n = s.struct.package, s.struct.name
        if package != open_package:
            if open_package is not None:
                out += ["", f"}}  // namespace {cpp_name(open_package)}::wire_shapes"]
            out += ["", f"namespace {cpp_name(package)}::wire_shapes {{"]
            open_package = package
        out.append("")
        source = os.path.basename(s.struct.path)
        out.append(f"// {package}.{n} ({source}:{s.struct.line})")
        fields = "{}"
        if s.fields:
            out.append(f"inline constexpr swarmbuild::WireField {n}_fields[] = {{")
            for f in s.fields:
                out.append(f"    {field_initializer(f, package)},  // line {f['line']}")
            out.append("};")
            fields = f"{n}_fields"
        fixed = -1 if s.fixed_bytes is None else s.fixed_bytes
        out.append(f'inline constexpr swarmbuild::WireStruct {n}_shape{{.name = "{n}", '
                   f".fields = {fields}, .minBytes = {s.min_bytes}, .fixedBytes = {fixed}, "
                   f".counts = {s.counts}}};")
    if open_package is not None:
        out += ["", f"}}  // namespace {cpp_name(open_package)}::wire_shapes"]
    for package in packages:
        out += ["", f"namespace {cpp_name(package)} {{", ""]
        for s in shapes:
            if s.struct.package == package:
                n = s.struct.name
                out += [
                    "template <>",
                    f"struct WireShapeOf<{n}> {{",
                    f"  static constexpr const swarmbuild::WireStruct& kShape = "
                    f"wire_shapes::{n}_shape;",
                    "};",
                ]
        # Structs of int64_t counters only: their members by name, so that code can copy them
        # from a field list of its own without spelling each member again.
        out += [
            "",
            "/// The members of an lcm-gen type made of scalar int64_t fields only, by name, in",
            "/// the order of the .lcm file: WireCounters<T>::kMembers.",
            "template <class T>",
            "struct WireCounters;",
        ]
        for s in shapes:
            m = s.struct.members
            if s.struct.package != package or not m or any(
                    x.type_name != "int64_t" or x.fixed_length or x.length_from for x in m):
                continue
            n = s.struct.name
            out += [
                "",
                "template <>",
                f"struct WireCounters<{n}> {{",
                f"  static constexpr std::pair<std::string_view, int64_t {n}::*> kMembers[] = {{",
            ]
            out += [f'      {{"{x.name}", &{n}::{x.name}}},' for x in m]
            out += ["  };", "};"]
        out += ["", f"}}  // namespace {cpp_name(package)}"]
    return "\n".join(out) + "\n"


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--output", required=True, help="the C++ header to write")
    ap.add_argument("lcm_files", nargs="+", help="the .lcm files")
    args = ap.parse_args(argv)
    try:
        structs: list[Struct] = []
        for path in args.lcm_files:
            try:
                with open(path, encoding="utf-8") as f:
                    text = f.read()
            except (OSError, UnicodeDecodeError) as e:
                raise LcmError(path, 1, f"cannot read the file ({e})") from None
            structs += Parser(path, text).parse()
        text = header(shapes_of(structs), [os.path.basename(p) for p in args.lcm_files])
    except LcmError as e:
        print(e, file=sys.stderr)
        return 1
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    with open(args.output, "w", encoding="utf-8") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
