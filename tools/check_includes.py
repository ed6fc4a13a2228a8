#!/usr/bin/env python3
"""Include what you use, for the standard library: every C++ file under cpp/ and tests/cpp/ must
include the standard header of each std:: name it uses, not get it through another header (g++ 12
and g++ 14 differ in what their headers pull in). A .cpp may rely on what its own header includes.

    python3 tools/check_includes.py          # lists what is missing; exit 1 if anything is
    python3 tools/check_includes.py --fix    # inserts the missing includes, sorted, in place

The table maps each std:: name to the header that declares it (cppreference); a name that is not
in the table is not checked.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEADERS: dict[str, tuple[str, ...]] = {
    "algorithm": (
        "max",
        "min",
        "clamp",
        "minmax",
        "max_element",
        "min_element",
        "sort",
        "stable_sort",
        "fill",
        "fill_n",
        "copy",
        "copy_n",
        "find",
        "find_if",
        "count",
        "count_if",
        "transform",
        "any_of",
        "all_of",
        "none_of",
        "lower_bound",
        "upper_bound",
        "equal_range",
        "reverse",
        "unique",
        "remove_if",
        "binary_search",
        "equal",
        "for_each",
        "nth_element",
        "min_max",
        "is_sorted",
        "partial_sort",
        "mismatch",
        "search",
        "generate",
        "replace",
        "rotate",
    ),
    "array": ("array",),
    "atomic": ("atomic", "atomic_bool", "atomic_int", "memory_order_relaxed"),
    "cassert": (),
    "chrono": ("chrono",),
    "cmath": (
        "sqrt",
        "abs",
        "fabs",
        "floor",
        "ceil",
        "round",
        "lround",
        "pow",
        "exp",
        "log",
        "log2",
        "sin",
        "cos",
        "tan",
        "asin",
        "acos",
        "atan",
        "atan2",
        "hypot",
        "isfinite",
        "isnan",
        "isinf",
        "fmod",
        "trunc",
        "ldexp",
        "frexp",
        "exp2",
        "cbrt",
        "nextafter",
        "copysign",
        "signbit",
        "fma",
        "lerp",
        "modf",
        "remainder",
        "nearbyint",
    ),
    "condition_variable": ("condition_variable",),
    "cstddef": ("size_t", "ptrdiff_t", "byte", "nullptr_t", "max_align_t"),
    "cstdint": (
        "uint8_t",
        "uint16_t",
        "uint32_t",
        "uint64_t",
        "int8_t",
        "int16_t",
        "int32_t",
        "int64_t",
        "uintptr_t",
        "intptr_t",
    ),
    "cstdio": (
        "printf",
        "fprintf",
        "snprintf",
        "sprintf",
        "fopen",
        "fclose",
        "FILE",
        "fflush",
        "puts",
        "fputs",
        "remove",
        "rename",
    ),
    "cstdlib": (
        "getenv",
        "exit",
        "abort",
        "strtod",
        "strtol",
        "strtoul",
        "malloc",
        "free",
        "system",
        "EXIT_SUCCESS",
        "EXIT_FAILURE",
        "setenv",
        "unsetenv",
    ),
    "cstring": ("memcpy", "memset", "memcmp", "strlen", "strcmp", "strncmp", "strerror", "memmove"),
    "deque": ("deque",),
    "exception": (
        "exception",
        "exception_ptr",
        "current_exception",
        "rethrow_exception",
        "terminate",
        "make_exception_ptr",
    ),
    "filesystem": ("filesystem",),
    "fstream": ("ifstream", "ofstream", "fstream"),
    "functional": ("function", "hash", "ref", "cref", "less", "greater", "plus", "invoke"),
    "initializer_list": ("initializer_list",),
    "iomanip": ("setw", "setprecision", "setfill", "quoted", "hex"),
    "iostream": ("cout", "cerr", "clog", "cin"),
    "iterator": (
        "back_inserter",
        "distance",
        "next",
        "prev",
        "advance",
        "istreambuf_iterator",
        "ostream_iterator",
    ),
    "limits": ("numeric_limits",),
    "list": ("list",),
    "map": ("map", "multimap"),
    "memory": (
        "unique_ptr",
        "make_unique",
        "shared_ptr",
        "make_shared",
        "weak_ptr",
        "enable_shared_from_this",
        "default_delete",
        "allocator",
    ),
    "mutex": ("mutex", "lock_guard", "unique_lock", "scoped_lock", "call_once", "once_flag"),
    "numeric": (
        "accumulate",
        "iota",
        "inner_product",
        "partial_sum",
        "gcd",
        "lcm",
        "reduce",
        "transform_reduce",
        "exclusive_scan",
        "inclusive_scan",
    ),
    "optional": ("optional", "nullopt", "make_optional", "nullopt_t", "bad_optional_access"),
    "ostream": ("ostream", "endl", "flush"),
    "random": (
        "mt19937",
        "mt19937_64",
        "uniform_real_distribution",
        "uniform_int_distribution",
        "normal_distribution",
        "random_device",
        "minstd_rand",
    ),
    "set": ("set", "multiset"),
    "sstream": ("ostringstream", "istringstream", "stringstream"),
    "stdexcept": (
        "runtime_error",
        "invalid_argument",
        "out_of_range",
        "logic_error",
        "range_error",
        "overflow_error",
        "domain_error",
        "length_error",
        "underflow_error",
    ),
    "string": (
        "string",
        "to_string",
        "stoi",
        "stol",
        "stod",
        "stof",
        "getline",
        "wstring",
        "stoul",
        "stoull",
        "char_traits",
    ),
    "string_view": ("string_view",),
    "system_error": ("error_code", "errc", "system_error", "generic_category", "system_category"),
    "thread": ("thread", "this_thread"),
    "tuple": ("tuple", "make_tuple", "tie", "get_tuple", "apply", "tuple_size", "forward_as_tuple"),
    "type_traits": (
        "is_same",
        "is_same_v",
        "enable_if_t",
        "enable_if",
        "decay_t",
        "is_floating_point_v",
        "is_integral_v",
        "remove_cv_t",
        "remove_reference_t",
        "conditional_t",
        "is_arithmetic_v",
        "is_floating_point",
        "is_integral",
        "is_trivially_copyable_v",
        "underlying_type_t",
        "is_enum_v",
        "void_t",
        "true_type",
        "false_type",
        "integral_constant",
        "is_base_of_v",
        "remove_cvref_t",
        "is_convertible_v",
        "is_signed_v",
        "is_unsigned_v",
        "invoke_result_t",
        "is_pointer_v",
        "is_const_v",
        "common_type_t",
        "is_constructible_v",
        "add_const_t",
    ),
    "unordered_map": ("unordered_map", "unordered_multimap"),
    "unordered_set": ("unordered_set",),
    "utility": (
        "move",
        "forward",
        "swap",
        "pair",
        "make_pair",
        "exchange",
        "declval",
        "index_sequence",
        "make_index_sequence",
        "in_place_type",
        "as_const",
        "integer_sequence",
    ),
    "variant": (
        "variant",
        "get_if",
        "holds_alternative",
        "visit",
        "monostate",
        "variant_size_v",
        "variant_alternative_t",
        "bad_variant_access",
        "variant_npos",
    ),
    "vector": ("vector",),
}
# Headers that declare a name as well as the one listed above (a file including either is fine).
ALSO_DECLARED_IN: dict[str, set[str]] = {
    "size_t": {"cstring", "cstdio", "cstdlib", "ctime", "cwchar"},
    "swap": {"algorithm"},
    "move": {"algorithm"},  # the three-iterator std::move
    "copy": set(),
    "abs": {"cstdlib"},
    "remove": {"algorithm"},
    "hash": {
        "string",
        "string_view",
        "memory",
        "optional",
        "variant",
        "system_error",
        "thread",
        "typeindex",
        "bitset",
        "vector",
    },
    "getline": {"istream"},
    "endl": {"iostream"},
    "flush": {"iostream"},
    "ostream": {"iostream", "fstream", "sstream"},
    "pair": {"map", "unordered_map"},
    "tuple_size": {"array", "utility"},
    "apply": set(),
    "get_tuple": set(),
    "exchange": set(),
    "initializer_list": {
        "vector",
        "string",
        "map",
        "set",
        "unordered_map",
        "unordered_set",
        "array",
        "algorithm",
        "list",
        "deque",
        "utility",
        "random",
        "valarray",
    },
    "next": set(),
}
NAME_TO_HEADER = {name: header for header, names in HEADERS.items() for name in names}
USE = re.compile(r"\bstd::(\w+)")
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
STD_INCLUDE = re.compile(r"^\s*#\s*include\s*<[a-z_]+>\s*$")
STRING = re.compile(r'"(?:\\.|[^"\\\n])*"')


def sources() -> list[Path]:
    files = []
    for top in ("cpp", "tests/cpp"):
        files += sorted(p for p in (ROOT / top).rglob("*") if p.suffix in {".h", ".cpp"})
    return files


def own_header(path: Path) -> Path | None:
    if path.suffix != ".cpp":
        return None
    header = path.with_suffix(".h")
    return header if header.exists() else None


def missing_headers(path: Path) -> list[str]:
    text = path.read_text()
    code = STRING.sub('""', COMMENT.sub("", text))
    included = set(INCLUDE.findall(text))
    header = own_header(path)
    if header is not None:
        included |= set(INCLUDE.findall(header.read_text()))
    need = set()
    for name in USE.findall(code):
        wanted = NAME_TO_HEADER.get(name)
        if wanted is None or wanted in included:
            continue
        if ALSO_DECLARED_IN.get(name, set()) & included:
            continue
        need.add(wanted)
    return sorted(need)


def insert(path: Path, headers: list[str]) -> None:
    """Adds `headers` to the file's block of standard includes, kept sorted; a file without one
    gets a block before its first include (after #pragma once and the file's comment)."""
    lines = path.read_text().splitlines(keepends=True)
    std = [i for i, line in enumerate(lines) if STD_INCLUDE.match(line)]
    new = [f"#include <{h}>\n" for h in headers]
    if std:
        last = std[-1]
        first = last
        while first > 0 and STD_INCLUDE.match(lines[first - 1]):
            first -= 1
        lines[first : last + 1] = sorted(set(lines[first : last + 1]) | set(new))
    else:
        anchor = next((i for i, line in enumerate(lines) if INCLUDE.match(line)), None)
        if anchor is None:
            anchor = next(i for i, line in enumerate(lines) if line.startswith("#pragma once")) + 1
            new = ["\n", *new]
        lines[anchor:anchor] = [*new, "\n"]
    path.write_text("".join(lines))


def main(argv: list[str]) -> int:
    fix = "--fix" in argv
    problems = 0
    for path in sources():
        need = missing_headers(path)
        if not need:
            continue
        problems += 1
        rel = path.relative_to(ROOT)
        if fix:
            insert(path, need)
            print(f"{rel}: added {', '.join(f'<{h}>' for h in need)}")
        else:
            print(
                f"{rel}: uses std names from {', '.join(f'<{h}>' for h in need)} without including them"
            )
    if problems and not fix:
        print(
            f"{problems} file(s) do not include what they use (python3 tools/check_includes.py --fix)"
        )
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
