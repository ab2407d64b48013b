#!/usr/bin/python3
"""The link check (check_links.py) on small trees: it passes a good one and fails each mistake.

Run by ctest (docs.check_links_test) as /usr/bin/python3 tests/docs/check_links_test.py.
"""
import pathlib
import subprocess
import sys
import tempfile
import textwrap
import unittest

CHECKER = pathlib.Path(__file__).resolve().parent / "check_links.py"

GOOD_README = textwrap.dedent("""\
    # Top

    See [the module](src/mod/README.md#results-fig-4--with-code), [its folder](src/mod),
    [a section here](#a-repeated-heading-1), ![a figure](src/mod/figure.png),
    [the web](https://example.org/x#y) and [a reference][ref].

    [ref]: src/mod/README.md#top-of-mod

    Code is not checked: `[no](missing.md)`.

    ```bash
    echo "[no](missing.md)"
    ```

    ## A repeated heading

    ## A repeated heading
    """)

MODULE_README = textwrap.dedent("""\
    # Top of mod

    ## Results: Fig. 4 — with `code`

    Back to the [top](../../README.md).
    """)


def make_tree(root, readme=GOOD_README, source_comment="// plain comment\n"):
    """A small repository: a README, a module README with a figure, a source file."""
    (root / "src" / "mod").mkdir(parents=True)
    (root / "README.md").write_text(readme, encoding="utf-8")
    (root / "src" / "mod" / "README.md").write_text(MODULE_README, encoding="utf-8")
    (root / "src" / "mod" / "figure.png").write_bytes(b"png")
    (root / "src" / "mod" / "code.h").write_text(source_comment, encoding="utf-8")
    for skipped in ("build/deps", "results/sweep", ".git"):  # not checked
        (root / skipped).mkdir(parents=True)
        (root / skipped / "README.md").write_text("[dead](nothing.md)\n", encoding="utf-8")


def check(root):
    """Exit code and output of the check over `root`."""
    run = subprocess.run([sys.executable, str(CHECKER), str(root)], capture_output=True,
                         text=True, check=False)
    return run.returncode, run.stdout + run.stderr


class CheckLinksTest(unittest.TestCase):
    def run_tree(self, **kwargs):
        with tempfile.TemporaryDirectory() as folder:
            root = pathlib.Path(folder)
            make_tree(root, **kwargs)
            return check(root)

    def assert_fails(self, expected, **kwargs):
        code, out = self.run_tree(**kwargs)
        self.assertEqual(code, 1, out)
        self.assertIn(expected, out)

    def test_a_good_tree_passes_and_build_results_and_hidden_folders_are_skipped(self):
        code, out = self.run_tree()
        self.assertEqual(code, 0, out)
        self.assertIn("2 Markdown files, 7 links", out)

    def test_a_dead_link_fails(self):
        self.assert_fails("README.md:3: dead link 'src/mod/READ.md'",
                          readme="# Top\n\n[x](src/mod/READ.md)\n")

    def test_a_dead_anchor_fails(self):
        self.assert_fails("dead anchor 'src/mod/README.md#results'",
                          readme="# Top\n\n[x](src/mod/README.md#results)\n")

    def test_a_dead_anchor_in_the_same_file_fails(self):
        self.assert_fails("dead anchor '#top-1'", readme="# Top\n\n[x](#top-1)\n")

    def test_a_link_into_shared_fails(self):
        self.assert_fails("points into shared/", readme="# Top\n\n[x](shared/design/a.md)\n")

    def test_links_leaving_the_repository_fail(self):
        self.assert_fails("leaves the repository", readme="# Top\n\n[x](../outside.md)\n")
        self.assert_fails("path from the root", readme="# Top\n\n[x](/work/a.md)\n")
        self.assert_fails("leaves the repository", readme="# Top\n\n[x](file:///etc/passwd)\n")

    def test_mentioning_the_design_notes_fails(self):
        self.assert_fails("README.md:3: mentions the design notes",
                          readme="# Top\n\nAs `shared/design/model.md` says.\n")
        self.assert_fails("src/mod/code.h:1: mentions the design notes",
                          source_comment="// shared model.md section 3\n")

    def test_a_readme_no_link_reaches_fails(self):
        self.assert_fails("src/mod/README.md: no chain of links from README.md reaches it",
                          readme="# Top\n\nNo links.\n")

    def test_a_comment_naming_a_missing_section_fails(self):
        self.assert_fails('src/mod/code.h:1: src/mod/README.md has no section "Light"',
                          source_comment='// (README, "Light")\n')
        self.assert_fails("'src/nope/README.md' does not exist",
                          source_comment='// (src/nope/README.md, "Top")\n')

    def test_a_comment_naming_a_true_section_passes(self):
        code, out = self.run_tree(source_comment='// (README, "Results: Fig. 4 — with code";'
                                  ' src/mod/README.md, "Top of mod")\n')
        self.assertEqual(code, 0, out)


if __name__ == "__main__":
    unittest.main()
