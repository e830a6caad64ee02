#!/usr/bin/python3
"""Checks the property tables of the user guide against the plugin's XML.

Every property of the filter's proxy must appear exactly once in a docs table
whose header starts with "Python name", with its panel group (and "advanced"
where the XML hides it behind the gear), its default and, for an enumeration,
every value. The tables are the reference users read: this keeps them from
drifting from the panel. Standard library only (Debian's python3).

Usage: check_property_tables.py XML DOCS_DIR [--self-test]
"""

import pathlib
import re
import sys
import xml.etree.ElementTree as ET

PROXY = "SchlierenImage"
TEMPLATE_FRAGMENT = re.compile(r"@[A-Za-z0-9_]+@")
QUOTED = re.compile(r"'([^']*)'")


class Property:
    def __init__(self, name, group, advanced, default, enum_values):
        self.name = name  # the Python name: the XML label without spaces
        self.group = group
        self.advanced = advanced
        self.default = default  # the text a table must show, normalised
        self.enum_values = enum_values  # [] unless an enumeration


def _xml_default(element):
    """The default as a table shows it: an enumeration's text, a number list,
    a quoted string, or what ParaView's domain picks for array selections."""
    tag = element.tag
    if tag == "InputProperty":
        return "none"
    domain = element.find("ArrayListDomain")
    if domain is not None:
        hints = element.find("Hints")
        if hints is not None and hints.find("NoDefault") is not None:
            return "[]"
        # A default naming the domain's none entry (the lookup by name).
        named = (element.get("default_values") or "").split(";")[-1]
        if domain.get("none_string") and named == domain.get("none_string"):
            return "'%s'" % named
        return "first array"
    values = element.get("default_values")
    entries = element.findall("EnumerationDomain/Entry")
    if entries:
        for entry in entries:
            if entry.get("value") == values:
                return "'%s'" % entry.get("text")
        raise ValueError("%s: default %s is no enumeration value" % (element.get("name"), values))
    if tag == "StringVectorProperty":
        return "'%s'" % (values or "")
    return _normalise_numbers(values)


def _normalise_numbers(text):
    """'512 512', '[512, 512]' and '5.12e2 512' all read as [512.0, 512.0]."""
    parts = [p for p in re.split(r"[\s,\[\]]+", text.strip()) if p]
    try:
        numbers = [float(p) for p in parts]
    except ValueError:
        return None
    return repr(numbers)


def read_xml(path):
    text = TEMPLATE_FRAGMENT.sub("", pathlib.Path(path).read_text(encoding="utf-8"))
    root = ET.fromstring(text)
    proxy = root.find(".//SourceProxy[@name='%s']" % PROXY)
    if proxy is None:
        raise ValueError("%s: no SourceProxy named %s" % (path, PROXY))
    group_of = {}
    for group in proxy.findall("PropertyGroup"):
        for member in group.findall("Property"):
            group_of[member.get("name")] = group.get("label")
    properties = {}
    for element in proxy:
        if not element.tag.endswith("Property") or element.tag == "PropertyGroup":
            continue
        if element.get("information_only") == "1":
            continue  # a report scripts read (docs/guide/image-sets.md), not a setting
        label = element.get("label") or element.get("name")
        name = label.replace(" ", "")
        properties[name] = Property(
            name,
            group_of.get(element.get("name")),
            element.get("panel_visibility") == "advanced",
            _xml_default(element),
            [e.get("text") for e in element.findall("EnumerationDomain/Entry")],
        )
    return properties


def _cells(line):
    line = line.strip()
    if not (line.startswith("|") and line.endswith("|")):
        return None
    return [c.strip() for c in line[1:-1].split("|")]


def read_tables(docs_dir):
    """Rows of every property table: (file, line, {column: text})."""
    rows = []
    for path in sorted(pathlib.Path(docs_dir).rglob("*.md")):
        lines = path.read_text(encoding="utf-8").splitlines()
        header = None
        for number, line in enumerate(lines, 1):
            cells = _cells(line)
            if cells is None:
                header = None
                continue
            if header is None:
                if cells[0].lower() == "python name":
                    header = [c.lower() for c in cells]
                continue
            if set("".join(cells)) <= set("-: "):
                continue  # the separator row
            rows.append((path, number, dict(zip(header, cells))))
    return rows


def _row_name(cell):
    match = re.match(r"`([A-Za-z0-9]+)`", cell)
    return match.group(1) if match else cell


def _row_default(cell):
    """The default cell's value: its first code span, or its plain text."""
    match = re.search(r"`([^`]*)`", cell)
    text = match.group(1) if match else cell
    if text.startswith("'") or text in ("none", "first array", "[]"):
        return text
    return _normalise_numbers(text) or text


def check(properties, rows):
    problems = []
    seen = {}
    for path, number, row in rows:
        where = "%s:%d" % (path, number)
        for column in ("group", "default", "values"):
            if column not in row:
                problems.append("%s: property table without a '%s' column" % (where, column))
        name = _row_name(row.get("python name", ""))
        if name in seen:
            problems.append("%s: %s listed twice (first at %s)" % (where, name, seen[name]))
            continue
        seen[name] = where
        prop = properties.get(name)
        if prop is None:
            problems.append("%s: extra property %s: not in the XML" % (where, name))
            continue
        group = row.get("group", "")
        advanced = "(advanced)" in group
        group = group.replace("(advanced)", "").strip()
        if group != prop.group:
            problems.append("%s: %s: wrong group '%s', the XML has '%s'" % (where, name, group, prop.group))
        if advanced != prop.advanced:
            problems.append(
                "%s: %s: the XML %s it advanced" % (where, name, "marks" if prop.advanced else "does not mark")
            )
        default = _row_default(row.get("default", ""))
        if default != prop.default:
            problems.append(
                "%s: %s: wrong default %s, the XML has %s" % (where, name, row.get("default", ""), prop.default)
            )
        if prop.enum_values:
            listed = QUOTED.findall(row.get("values", ""))
            for value in prop.enum_values:
                if value not in listed:
                    problems.append("%s: %s: missing enumeration value '%s'" % (where, name, value))
            for value in listed:
                if value not in prop.enum_values:
                    problems.append("%s: %s: extra enumeration value '%s'" % (where, name, value))
    for name in properties:
        if name not in seen:
            problems.append("missing property %s (group %s): in no docs table" % (name, properties[name].group))
    return problems


def self_test(properties, rows):
    """Each kind of drift must be reported: break a copy of the tables."""
    def first(predicate):
        return next(i for i, (_, _, r) in enumerate(rows) if predicate(properties.get(_row_name(r["python name"]))))

    def changed(index, column, text):
        copy = [(p, n, dict(r)) for p, n, r in rows]
        copy[index][2][column] = text
        return copy

    enum_row = first(lambda p: p is not None and len(p.enum_values) > 1)
    enum_prop = properties[_row_name(rows[enum_row][2]["python name"])]
    dropped = enum_prop.enum_values[-1]
    cases = [
        ("missing property", rows[1:], "missing property"),
        ("extra property", rows + [changed(0, "python name", "`NoSuchProperty`")[0]], "extra property"),
        ("wrong default", changed(0, "default", "`12345`"), "wrong default"),
        ("wrong group", changed(0, "group", "Nowhere"), "wrong group"),
        (
            "missing enumeration value",
            changed(enum_row, "values", rows[enum_row][2]["values"].replace("'%s'" % dropped, "")),
            "missing enumeration value '%s'" % dropped,
        ),
        ("listed twice", rows + [rows[0]], "listed twice"),
    ]
    failures = []
    for label, broken, expected in cases:
        if not any(expected in problem for problem in check(properties, broken)):
            failures.append("drift not reported: %s" % label)
    return failures


def main(argv):
    if len(argv) not in (3, 4) or (len(argv) == 4 and argv[3] != "--self-test"):
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    properties = read_xml(argv[1])
    rows = read_tables(argv[2])
    if not rows:
        print("no property table (header '| Python name | ...') under %s" % argv[2])
        return 1
    problems = self_test(properties, rows) if len(argv) == 4 else check(properties, rows)
    for problem in problems:
        print(problem)
    if problems:
        return 1
    what = "each kind of drift is reported" if len(argv) == 4 else "tables match the XML"
    print("%d properties, %d table rows: %s" % (len(properties), len(rows), what))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
