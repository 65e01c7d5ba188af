"""``python -m bench`` is a loop over bench/sections.py's SECTIONS: a section is one entry there,
``--skip`` names it, and a failing section is reported in its place without losing the others."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is the repository's, not the installed package's
    sys.path.insert(0, str(ROOT))

import bench.__main__ as bench_main  # noqa: E402
from bench import sections  # noqa: E402


def test_section_names_are_unique_and_every_one_callable():
    names = [s.name for s in sections.SECTIONS]
    assert len(names) == len(set(names))
    assert {"ops", "forms", "c", "callgrind", "explog", "peers", "numpy", "memory", "pinocchio", "regen", "claims", "m4",
            "accuracy"} <= set(names)
    assert all(callable(s.run) and s.title for s in sections.SECTIONS)


def _boom(ctx):
    raise RuntimeError("the emulator caught fire")


TOY = (sections.Section("one", "First", lambda ctx: "body one\n"),
       sections.Section("two", "Second", _boom),
       sections.Section("three", "Third", lambda ctx: "body three"))


@pytest.fixture
def toy(monkeypatch):
    monkeypatch.setattr(bench_main, "SECTIONS", TOY)
    monkeypatch.setattr(bench_main, "header", lambda ctx, seconds: "# header")


def test_main_runs_the_sections_in_order_and_reports_a_failure_in_place(toy, tmp_path, capsys):
    out = tmp_path / "B.md"
    assert bench_main.main(["--out", str(out)]) == 0
    text = out.read_text()
    assert text.index("## First\n\nbody one\n") < text.index("## Second") < text.index("## Third\n\nbody three\n")
    failed = text[text.index("## Second"):text.index("## Third")]
    assert "**This section failed:**" in failed and "RuntimeError: the emulator caught fire" in failed
    assert capsys.readouterr().out == text + "\n"


def test_skip_leaves_a_section_out_and_refuses_unknown_names(toy, tmp_path, capsys):
    out = tmp_path / "B.md"
    bench_main.main(["--out", str(out), "--skip", "two", "--skip", "one"])
    text = out.read_text()
    assert "## First" not in text and "## Second" not in text and "## Third" in text
    with pytest.raises(SystemExit) as e:
        bench_main.main(["--out", str(out), "--skip", "nonsense"])
    assert e.value.code == 2
    assert "invalid choice: 'nonsense'" in capsys.readouterr().err


def test_only_runs_the_named_sections_and_writes_no_file_unless_asked(toy, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(bench_main, "ROOT", tmp_path)  # where BENCHMARKS.md would be written
    assert bench_main.main(["--only", "three", "--only", "one"]) == 0
    text = capsys.readouterr().out
    assert "## First" in text and "## Third" in text and "## Second" not in text
    assert text.index("## First") < text.index("## Third")  # in SECTIONS' order, not the options'
    assert not (tmp_path / "BENCHMARKS.md").exists()  # one section must not replace the whole file
    out = tmp_path / "one.md"
    bench_main.main(["--only", "one", "--out", str(out)])
    assert "## First" in out.read_text() and "## Third" not in out.read_text()
    with pytest.raises(SystemExit) as e:
        bench_main.main(["--only", "one", "--skip", "two"])
    assert e.value.code == 2


def test_update_replaces_only_the_sections_run_and_says_where_they_were_measured(toy, tmp_path, monkeypatch):
    out = tmp_path / "B.md"
    out.write_text("# header\n\nintro\n\n## First\n\nold one\n\n## Second\n\nold two\n\n## Third\n\nold three\n")
    monkeypatch.setattr(bench_main, "commit", lambda: "abc1234")
    assert bench_main.main(["--only", "three", "--update", "--out", str(out)]) == 0
    assert out.read_text() == ("# header\n\nintro\n\n## First\n\nold one\n\n## Second\n\nold two\n\n"
                               "## Third\n\n_Measured at commit abc1234, apart from the rest of this file._\n\n"
                               "body three\n\n")


def test_update_finds_a_renamed_section_between_its_neighbours_and_places_a_new_one_in_order():
    order = "".join(f"## {s.title}\n\nold\n\n" for s in sections.SECTIONS)
    renamed = order.replace(sections.SECTIONS[3].title, "An older title of the fourth")
    fourth, sixth = sections.SECTIONS[3], sections.SECTIONS[5]
    text = bench_main.splice("# h\n\n" + renamed, {fourth.name: f"## {fourth.title}\n\nnew\n"}, "c0ffee0")
    assert "An older title" not in text and text.count(f"## {fourth.title}\n") == 1
    assert text.index(sections.SECTIONS[2].title) < text.index("new") < text.index(sections.SECTIONS[4].title)
    missing = order.replace(f"## {sixth.title}\n\nold\n\n", "")
    text = bench_main.splice(missing, {sixth.name: f"## {sixth.title}\n\nnew\n"}, "c0ffee0")
    assert text.index(sections.SECTIONS[4].title) < text.index(sixth.title) < text.index(sections.SECTIONS[6].title)


def test_update_needs_only_and_an_existing_file(toy, tmp_path, capsys):
    for argv in (["--update", "--out", str(tmp_path / "B.md")], ["--only", "one", "--update", "--out", str(tmp_path / "none.md")]):
        with pytest.raises(SystemExit) as e:
            bench_main.main(argv)
        assert e.value.code == 2
    err = capsys.readouterr().err
    assert "--update needs --only" in err and "none.md does not exist" in err
