#!/usr/bin/python3
"""Checks the links of the repository's documentation (ctest: docs.links).

    /usr/bin/python3 tests/docs/check_links.py [ROOT]

ROOT (default: the repository this file is in) is searched for *.md files (folders named
build*, node_modules, hidden folders and the top-level results/ are skipped). In each, every
Markdown link and image, [text](target) and [id]: target, outside code blocks and code spans
must be one of:
  - a web address (http://, https://, mailto:), not checked;
  - a path relative to the file that exists inside ROOT, not under ROOT/shared/;
  - with '#anchor', a heading of the target .md file (or of this file for a bare '#anchor'),
    by GitHub's heading slugs: lowercase, markup dropped, every character but letters, digits,
    '-', '_' and spaces removed, spaces to '-', '-1', '-2', ... for repeated headings.
A path from the root ('/...'), a path that leaves ROOT, and a mention of the design notes
(shared/design, shared/paper, shared/reference, model.md: not part of the repository) fail,
and so does a README.md that no chain of links from ROOT/README.md reaches.

Source files (under src, camera, tests, experiments, assets) must not mention the design notes
either, and their comments that point into a README by section, `README, "Section"` or
`path/README.md, "Section"`, must point somewhere true: the README (a bare README is the one
of the comment's folder, else the top-level one) must have a heading with that text.

Prints one line per problem, FILE:LINE: what, and exits 1 if there is any, else 0.
"""
import pathlib
import re
import sys

SKIPPED_DIRS = {"node_modules"}
WEB = re.compile(r"^(https?:|mailto:)", re.IGNORECASE)
INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]"  # [text], one level of [] inside
                         r"\(\s*(<[^>]*>|[^()\s]*(?:\([^()\s]*\)[^()\s]*)*)"  # (target
                         r"(?:\s+\"[^\"]*\"|\s+'[^']*')?\s*\)")  # optional "title")
REFERENCE_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*(\S+)")
CODE_SPAN = re.compile(r"(`+)(.+?)\1")
HEADING = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
DESIGN_NOTES = re.compile(r"shared/(design|paper|reference)\b|\bmodel\.md\b")
COMMENT_REF = re.compile(r"((?:[\w.-]+/)*README(?:\.md)?), \"([^\"]+)\"")
COMMENT_DIRS = ("src", "camera", "tests", "experiments", "assets")
COMMENT_EXTS = {".h", ".cc", ".py", ".yaml", ".txt", ".urdf", ".obj", ".cmake"}
CHECKER_DIR = pathlib.Path(__file__).resolve().parent  # its own texts quote the forms above


def skipped(path, root):
    """True for files below a folder the check leaves out: build*, node_modules, hidden folders
    (.git, staging folders) and results/ at the top (what runs wrote, as .gitignore says)."""
    parts = path.relative_to(root).parts[:-1]
    if parts and parts[0] == "results":
        return True
    return any(p in SKIPPED_DIRS or p.startswith(("build", ".")) for p in parts)


def markdown_files(root):
    return sorted(p for p in root.rglob("*.md") if p.is_file() and not skipped(p, root))


def prose_lines(text):
    """(line number, line, line with code spans blanked) outside fenced code blocks."""
    fence = None
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.lstrip()
        marker = re.match(r"(`{3,}|~{3,})", stripped)
        if fence is None and marker:
            fence = marker.group(1)[0] * len(marker.group(1))
            continue
        if fence is not None:
            if stripped.startswith(fence):
                fence = None
            continue
        yield number, line, CODE_SPAN.sub(lambda m: " " * len(m.group(0)), line)


def slug(heading):
    """GitHub's anchor of a heading's text."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # links: their text
    text = re.sub(r"<[^>]+>", "", text)  # inline HTML
    text = text.replace("`", "").lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache):
    """Every anchor the headings of a Markdown file define."""
    if path not in cache:
        seen = {}
        found = set()
        for _, line, _ in prose_lines(path.read_text(encoding="utf-8")):
            m = HEADING.match(line)
            if not m:
                continue
            base = slug(m.group(2))
            count = seen.get(base, 0)
            seen[base] = count + 1
            found.add(base if count == 0 else f"{base}-{count}")
        cache[path] = found
    return cache[path]


def heading_texts(path):
    """The plain texts of a Markdown file's headings."""
    texts = set()
    for _, line, _ in prose_lines(path.read_text(encoding="utf-8")):
        m = HEADING.match(line)
        if m:
            texts.add(m.group(2).replace("`", ""))
    return texts


def check_target(md, target, root, cache):
    """What is wrong with one link target of `md`, or None."""
    target = target.strip("<>")
    if WEB.match(target):
        return None
    if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.IGNORECASE):
        return f"link '{target}' leaves the repository"
    path_part, _, anchor = target.partition("#")
    if path_part.startswith("/"):
        return f"link '{target}' is a path from the root: it leaves the repository"
    resolved = (md.parent / path_part).resolve() if path_part else md.resolve()
    try:
        inside = resolved.relative_to(root.resolve())
    except ValueError:
        return f"link '{target}' leaves the repository"
    if inside.parts and inside.parts[0] == "shared":
        return f"link '{target}' points into shared/, which is not part of the repository"
    if not resolved.exists():
        return f"dead link '{target}': {inside} does not exist"
    if anchor:
        if resolved.suffix != ".md" or not resolved.is_file():
            return f"link '{target}' has an anchor but {inside} is no Markdown file"
        if anchor not in anchors(resolved, cache):
            return f"dead anchor '{target}': {inside} has no heading '#{anchor}'"
    return None


def linked_markdown(md, target):
    """The Markdown file a link of `md` leads to (a folder's README.md), or None."""
    path_part = target.strip("<>").partition("#")[0]
    if not path_part or WEB.match(path_part):
        return None
    resolved = (md.parent / path_part).resolve()
    if resolved.is_dir():
        resolved = resolved / "README.md"
    return resolved if resolved.suffix == ".md" and resolved.is_file() else None


def unreachable_readmes(files, root, edges):
    """The README.md files that no chain of links from ROOT/README.md reaches."""
    start = (root / "README.md").resolve()
    if not start.is_file():
        return []
    seen, todo = {start}, [start]
    while todo:
        for nxt in edges.get(todo.pop(), ()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return [md for md in files if md.name == "README.md" and md.resolve() not in seen]


def check_markdown(md, root, cache, edges):
    """The problems of one Markdown file, and how many links it has; its links into other
    Markdown files are added to `edges`."""
    problems = []
    links = 0
    rel = md.relative_to(root)
    for number, raw, line in prose_lines(md.read_text(encoding="utf-8")):
        targets = [m.group(1) for m in INLINE_LINK.finditer(line)]
        ref = REFERENCE_DEF.match(line)
        if ref:
            targets.append(ref.group(1))
        links += len(targets)
        for target in targets:
            why = check_target(md, target, root, cache)
            if not why and linked_markdown(md, target):
                edges.setdefault(md.resolve(), set()).add(linked_markdown(md, target))
            if why:
                problems.append(f"{rel}:{number}: {why}")
        if DESIGN_NOTES.search(raw):
            problems.append(f"{rel}:{number}: mentions the design notes "
                            f"('{DESIGN_NOTES.search(raw).group(0)}'), which a clone does not have")
    return problems, links


def comment_readme(source, name, root):
    """The README a comment of `source` names."""
    if "/" in name:
        return root / (name if name.endswith(".md") else name + ".md")
    own = source.parent / "README.md"
    return own if own.exists() else root / "README.md"


def check_comments(root):
    """The problems of comments naming README sections, and how many there are."""
    problems = []
    refs = 0
    for top in COMMENT_DIRS:
        for source in sorted((root / top).rglob("*")):
            if source.suffix not in COMMENT_EXTS or not source.is_file() or skipped(source, root):
                continue
            if source.resolve().parent == CHECKER_DIR:
                continue
            text = source.read_text(encoding="utf-8", errors="replace")
            for number, line in enumerate(text.splitlines(), 1):
                if DESIGN_NOTES.search(line):
                    problems.append(f"{source.relative_to(root)}:{number}: mentions the design "
                                    f"notes ('{DESIGN_NOTES.search(line).group(0)}'), which a "
                                    "clone does not have")
                for m in COMMENT_REF.finditer(line):
                    refs += 1
                    readme = comment_readme(source, m.group(1), root)
                    rel = source.relative_to(root)
                    if not readme.exists():
                        problems.append(f"{rel}:{number}: '{m.group(1)}' does not exist")
                    elif m.group(2) not in heading_texts(readme):
                        problems.append(f"{rel}:{number}: {readme.relative_to(root)} has no "
                                        f"section \"{m.group(2)}\"")
    return problems, refs


def main(argv):
    root = pathlib.Path(argv[1] if len(argv) > 1 else pathlib.Path(__file__).parents[2])
    root = root.resolve()
    cache = {}
    edges = {}
    files = markdown_files(root)
    problems = []
    links = 0
    for md in files:
        found, n = check_markdown(md, root, cache, edges)
        problems += found
        links += n
    for md in unreachable_readmes(files, root, edges):
        problems.append(f"{md.relative_to(root)}: no chain of links from README.md reaches it")
    comment_problems, comment_refs = check_comments(root)
    problems += comment_problems
    for p in problems:
        print(p)
    print(f"check_links: {len(files)} Markdown files, {links} links, {comment_refs} README "
          f"sections named in comments; {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
