#!/usr/bin/python3
"""The docs check (issue 28, item 4), run by scripts/check_docs.sh.

For README.md and every docs/*.md under ROOT:
- every `rpr ...` command line (in fenced code blocks and in inline code) names a real
  subcommand (and pairs sub-subcommand) and only flags that its `--help` lists; the keys of its
  `--set key=value` overrides are declared;
- every relative link resolves to a file or folder, and every `#anchor` to a heading of the
  target page (GitHub's heading anchors);
- every config key named in backticks (`train.lr`, `loader.rotate_deg: 20`, `--set` keys) is
  declared (`rpr keys --markdown`).
Problems are printed as FILE:LINE: problem; the exit status is 1 when there is any.
"""

import argparse
import os
import re
import shlex
import subprocess
import sys

# Endings that make a dotted backticked word a file name, not a key (as the C++ test has them).
FILE_SUFFIXES = {"md", "html", "json", "csv", "yaml", "txt", "npy", "pt", "png", "h", "cpp", "sh",
                 "py", "zip", "log", "load", "svg", "deb", "cff", "yml"}
KEY_TOKEN = re.compile(r"^([a-z_]+(?:\.[a-zA-Z_0-9*{},]+)+)(?:$|[=:\s])")
FLAG = re.compile(r"(?<![\w-])(--?[A-Za-z][\w-]*)")


class Rpr:
    """What the rpr binary declares: subcommands, their flags, config keys."""

    def __init__(self, binary):
        self.binary = binary
        self.help_cache = {}
        top = self.help([])
        self.subcommands = self.commands_in(top)
        self.children = {}
        for sub in self.subcommands:
            nested = self.commands_in(self.help([sub]))
            if nested:
                self.children[sub] = nested
        self.keys = set()
        out = self.run(["keys", "--markdown"])
        for m in re.finditer(r"^\| `([^`]+)` \|", out, re.M):
            self.keys.add(m.group(1))
        if not self.keys:
            sys.exit("check_docs: `%s keys --markdown` listed no keys" % binary)

    def run(self, args):
        proc = subprocess.run([self.binary] + args, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True)
        return proc.stdout

    def help(self, path):
        key = tuple(path)
        if key not in self.help_cache:
            self.help_cache[key] = self.run(list(path) + ["--help"])
        return self.help_cache[key]

    @staticmethod
    def commands_in(help_text):
        # CLI11 lists subcommands under "Subcommands:" as indented "name  description" lines.
        names = []
        section = None
        for line in help_text.splitlines():
            if re.match(r"^[A-Za-z].*:\s*$", line):
                section = line.strip().rstrip(":").lower()
                continue
            if section in ("subcommands", "commands"):
                m = re.match(r"^\s+([a-z][\w-]*)\b", line)
                if m:
                    names.append(m.group(1))
        return names

    def flags(self, path):
        return set(FLAG.findall(self.help(path))) | {"-h", "--help"}

    def key_declared(self, name):
        if name in self.keys:
            return True
        for key in self.keys:
            if key.endswith(".*") and name.startswith(key[:-1]) and "." not in name[len(key) - 1:]:
                return True
        return False

    def is_section(self, name):
        prefix = name + "."
        return any(k.startswith(prefix) for k in self.keys)


def github_anchors(text):
    """The anchors GitHub gives the headings of a Markdown page."""
    anchors = set()
    seen = {}
    in_fence = False
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            in_fence = not in_fence
            continue
        if in_fence:
            continue
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        title = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", m.group(1))  # links: their text
        title = re.sub(r"<[^>]+>", "", title)
        slug = title.strip().lower()
        slug = re.sub(r"[^\w\- ]", "", slug)  # drop punctuation (keeps letters, digits, _, -)
        slug = slug.replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        anchors.add(slug if n == 0 else "%s-%d" % (slug, n))
    return anchors


def code_spans(line):
    """Inline code spans of a line outside fenced blocks: (text, column)."""
    return [(m.group(2), m.start()) for m in re.finditer(r"(`+)(.+?)\1", line)]


def strip_code(line):
    return re.sub(r"(`+)(.+?)\1", "", line)


class Checker:
    def __init__(self, root, rpr):
        self.root = root
        self.rpr = rpr
        self.problems = []
        self.anchor_cache = {}

    def problem(self, path, line, text):
        self.problems.append("%s:%d: %s" % (os.path.relpath(path, self.root), line, text))

    def anchors_of(self, path):
        if path not in self.anchor_cache:
            with open(path, encoding="utf-8") as f:
                self.anchor_cache[path] = github_anchors(f.read())
        return self.anchor_cache[path]

    # --- commands -------------------------------------------------------------------------
    def check_command(self, path, line, text):
        try:
            tokens = shlex.split(text, comments=True)
        except ValueError:
            tokens = text.split()
        i = 0
        while i < len(tokens) and re.match(r"^[A-Z_][A-Z_0-9]*=", tokens[i]):
            i += 1  # environment assignments
        if i < len(tokens) and tokens[i].endswith("launch_local.sh"):
            i += 2  # tools/launch_local.sh N rpr ...
        if i >= len(tokens) or not (tokens[i] == "rpr" or tokens[i].endswith("/rpr")):
            return
        args = [t.strip("[]") for t in tokens[i + 1:]]
        args = [a for a in args if a and a not in ("...", "|")]
        if not args:
            return
        cmd = []
        if not args[0].startswith("-"):
            if args[0] not in self.rpr.subcommands:
                self.problem(path, line, "`rpr %s`: no such subcommand (rpr --help lists %s)"
                             % (args[0], ", ".join(self.rpr.subcommands)))
                return
            cmd = [args[0]]
            nested = self.rpr.children.get(args[0], [])
            if len(args) > 1 and args[1] in nested:
                cmd.append(args[1])
        allowed = self.rpr.flags(cmd)
        rest = args[len(cmd):]
        for j, arg in enumerate(rest):
            if not arg.startswith("-") or re.match(r"^-\d", arg):
                continue
            for flag_text in arg.split("|"):
                flag = flag_text.split("=", 1)[0]
                if flag and flag.startswith("-") and flag not in allowed:
                    self.problem(path, line, "`rpr %s`: flag %s is not in its --help"
                                 % (" ".join(cmd), flag))
            if arg == "--set" and j + 1 < len(rest):
                self.check_key(path, line, rest[j + 1].split("=", 1)[0], "--set")
            elif arg.startswith("--set="):
                self.check_key(path, line, arg[len("--set="):].split("=", 1)[0], "--set")

    # --- keys ----------------------------------------------------------------------------
    def check_key(self, path, line, name, where):
        first = name.split(".", 1)[0]
        if where == "--set":
            if "." not in name and (name in self.rpr.keys):
                return
            if name.isupper() or not re.match(r"^[a-z_][\w.*]*$", name):
                return  # a placeholder (KEY=VALUE)
        if not self.rpr.is_section(first) and where != "--set":
            return
        names = [name]
        brace = name.find("{")
        if brace >= 0:
            inner = name[brace + 1:name.find("}")]
            names = [name[:brace] + part for part in inner.split(",")]
        for n in names:
            if n.endswith(".*"):
                ok = self.rpr.is_section(n[:-2]) or self.rpr.key_declared(n)
            else:
                ok = self.rpr.key_declared(n) or self.rpr.is_section(n)
            if not ok:
                self.problem(path, line, "config key `%s` is not declared (rpr keys)" % n)

    def check_span_key(self, path, line, span):
        m = KEY_TOKEN.match(span)
        if not m:
            return
        name = m.group(1)
        last = name.rsplit(".", 1)[1]
        if last in FILE_SUFFIXES:
            return
        self.check_key(path, line, name, "backticks")

    # --- links ---------------------------------------------------------------------------
    def check_links(self, path, line, text):
        for m in re.finditer(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)", strip_code(text)):
            target = m.group(1)
            if re.match(r"^[a-z]+:", target):
                continue  # http:, https:, mailto:
            file_part, _, anchor = target.partition("#")
            dest = path if not file_part else os.path.normpath(
                os.path.join(os.path.dirname(path), file_part))
            if not os.path.exists(dest):
                self.problem(path, line, "link %s: no such file %s"
                             % (target, os.path.relpath(dest, self.root)))
                continue
            if anchor:
                if not dest.endswith(".md") or os.path.isdir(dest):
                    self.problem(path, line, "link %s: an anchor into a file that is not a "
                                 "Markdown page" % target)
                elif anchor not in self.anchors_of(dest):
                    self.problem(path, line, "link %s: %s has no heading with anchor #%s"
                                 % (target, os.path.relpath(dest, self.root), anchor))

    # --- a page --------------------------------------------------------------------------
    def check_file(self, path):
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        in_fence = False
        pending = ""
        pending_line = 0
        for number, line in enumerate(lines, 1):
            stripped = line.strip()
            if stripped.startswith("```"):
                in_fence = not in_fence
                pending = ""
                continue
            if in_fence:
                text = re.sub(r"^\$\s+", "", stripped)
                if pending:
                    text = pending + " " + text
                else:
                    pending_line = number
                if text.endswith("\\"):
                    pending = text[:-1]
                    continue
                pending = ""
                self.check_command(path, pending_line, text)
                # keys in `--set` are checked with the command; YAML is not checked here
                continue
            for span, _ in code_spans(line):
                span = span.strip()
                if re.match(r"^(\S*/)?rpr(\s|$)", span):
                    self.check_command(path, number, span)
                else:
                    self.check_span_key(path, number, span)
            self.check_links(path, number, line)

    def run(self):
        pages = [os.path.join(self.root, "README.md")]
        docs = os.path.join(self.root, "docs")
        if os.path.isdir(docs):
            pages += sorted(os.path.join(docs, p) for p in os.listdir(docs) if p.endswith(".md"))
        for page in pages:
            if os.path.exists(page):
                self.check_file(page)
        return self.problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", required=True, help="the tree holding README.md and docs/")
    parser.add_argument("--rpr", required=True, help="the rpr binary")
    args = parser.parse_args()
    problems = Checker(os.path.abspath(args.root), Rpr(args.rpr)).run()
    for p in problems:
        print(p)
    sys.stdout.flush()
    if problems:
        print("check_docs: %d problem(s)" % len(problems), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
