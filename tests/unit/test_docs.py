"""The documents state results only as the stored results have them: every summary row in the
README and docs/ is a row of results/summary.md, every verdict in the README's claim tables is
the one results/claims.json gives, and every link and picture points at a file that exists."""
import json
import re

import pytest

from tests.helpers import ROOT

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
# The README's claim-table columns: (test map, learner) per column header.
COLUMNS = {"Q": "q_learning", "MB": "model_based"}


def rows(text):
    """The cells of every Markdown table row, header and rule rows included."""
    return [[c.strip() for c in line.strip().strip("|").split("|")]
            for line in text.splitlines() if line.startswith("|")]


def section(text, heading):
    body = text.split(f"\n## {heading}\n", 1)[1]
    return body.split("\n## ", 1)[0]


def test_the_readme_stays_short():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 250


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_every_summary_row_is_the_stored_one(path):
    """A row that looks like results/summary.md's (figure, map, learner, method, three measures)
    must be one of its lines, verbatim: a rerun that moves a number makes the copy fail."""
    stored = set((ROOT / "results" / "summary.md").read_text().splitlines())
    controls = set(section((ROOT / "results" / "CLAIMS.md").read_text(),
                           "Prediction against its controls (paper variant)").splitlines())
    copied = [line for line in path.read_text().splitlines()
              if re.match(r"\| (fig\d|predicate) \| \w+ \| (q_learning|model_based) \|", line)]
    for line in copied:
        assert line in stored | controls, f"{path.name}: {line}"
    if path.name == "README.md":  # Figs. 3-5: 3 maps x 2 learners x 4 methods; their controls
        assert sum(line in stored for line in copied) == 24
        assert sum(line in controls for line in copied) == 6


def described(c) -> str:
    notes = [f"Holm: {c['verdict_holm']}"] if c["verdict_holm"] != c["verdict"] else []
    notes += ["halves disagree"] if c.get("seed_unstable") else []
    notes += ([f"no benefit: {c['no_benefit']['default']}"]
              if c["claim"] == "R4" and "no_benefit" in c else [])
    return "; ".join([c["verdict"], *notes])


def test_the_readme_verdicts_are_the_stored_ones():
    """Each cell of the README's claim tables against claims.json: the paper variant's verdict,
    its Holm-corrected verdict where that differs, "halves disagree" where the cell is
    seed-unstable, the equivalence test's outcome where there is one, and the authors_code
    variant's verdict in brackets exactly where it differs."""
    records = {(c["claim"], c["env"], c["learner"], c["config_variant"]): c
               for c in json.loads((ROOT / "results" / "claims.json").read_text())}
    verdicts = {k: described(c) if k[3] == "paper" else c["verdict"] for k, c in records.items()}
    text = section((ROOT / "README.md").read_text(), "The paper's claims, checked")
    tables = [t for t in re.split(r"\n\s*\n", text) if t.startswith("| claim |")]
    assert len(tables) == 2
    grid, rest = rows(tables[0]), rows(tables[1])
    places = [tuple(h.split()) for h in grid[0][1:]]
    seen = set()
    for cells in grid[2:]:
        claim = cells[0].split(":")[0]
        for (env, short), cell in zip(places, cells[1:]):
            key = (claim, env, COLUMNS[short])
            paper = verdicts.get((*key, "paper"))
            authors = verdicts.get((*key, "authors_code"))
            expected = "" if paper is None else (
                paper if authors in (None, paper.split(";")[0])
                else f"{paper} (authors_code: {authors})")
            assert cell == expected, (key, cell)
            if paper:
                seen.add(key)
    for claim, verdict in ((c[0].split(":")[0], c[1]) for c in rest[2:]):
        matches = [v for (name, _, _, variant), v in verdicts.items()
                   if name == claim and variant == "paper"]
        assert matches == [verdict], claim
        seen.add(claim)
    # every claim of the paper variant is in one of the two tables
    stored = {k[:3] if k[0][0] in "GE" else k[0] for k in verdicts if k[3] == "paper"}
    assert stored == seen


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_every_link_and_picture_exists(path):
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", path.read_text()):
        if re.match(r"\w+://", target):
            continue
        assert (path.parent / target).exists(), f"{path.name} links {target}"


FOUR = ("no transfer", "transfer by shared features", "transfer by abstract policy",
        "transfer by prediction")  # the paper's methods (the tables add prediction's controls)


def test_the_cheapest_method_is_where_the_docs_say():
    """docs/results.md: in Figs. 3-5 prediction's cost of learning is below no transfer's in
    all six map and learner cells and the lowest of the four methods in all but test map 2
    with Q-learning (where abstract policy's is). The cost of learning is stored as the
    (negative) reward lost, so the lowest cost is the largest value."""
    costs = {}
    for line in (ROOT / "results" / "summary.md").read_text().splitlines():
        cells = [c.strip() for c in line.split("|")[1:-1]]
        if len(cells) == 7 and cells[0] in ("fig3", "fig4", "fig5") and \
                cells[3].split(" (")[0] in FOUR:  # the cost-of-learning table, the paper's methods
            method = cells[3].split(" (")[0]
            costs.setdefault((cells[1], cells[2]), {})[method] = float(
                cells[4].split(" [")[0].replace(",", ""))
    assert len(costs) == 6
    for cell, by_method in costs.items():
        assert by_method["transfer by prediction"] > by_method["no transfer"], cell
    lowest = {cell: max(by_method, key=by_method.get) for cell, by_method in costs.items()}
    assert {cell for cell, m in lowest.items() if m != "transfer by prediction"} == {
        ("test2", "q_learning")}
    assert lowest[("test2", "q_learning")] == "transfer by abstract policy"
    text = " ".join((ROOT / "docs" / "results.md").read_text().split())
    assert "the lowest of the four methods in five of the six map and learner cells: in test " \
           "map 2 with Q-learning abstract policy's is lower" in text


def test_the_readme_tables_of_the_authors_program_are_the_stored_ones():
    """The README's tables of the authors' C# program beside variant=authors_code are rows of
    the comparison make figures writes from the stored runs
    (results/variants/authors_code/AUTHORS_CSHARP.md), and every map compared is shown."""
    stored = (ROOT / "results" / "variants" / "authors_code" / "AUTHORS_CSHARP.md").read_text()
    text = section((ROOT / "README.md").read_text(), "The authors' own program")
    copied = [line for line in text.splitlines() if line.startswith("|")]
    assert copied
    for line in copied:
        assert line in stored.splitlines(), line
    maps = [cells[0] for cells in rows(stored.split("\n## ")[0])[2:]]
    assert maps and all(any(line.startswith(f"| {m} |") for line in copied) for m in maps)


def test_the_readmes_sentence_on_test_map_3_is_the_stored_comparison():
    """The one comparison of the authors' program not shown equivalent, as the README words it,
    is the stored one: its difference, margin and TOST p."""
    stored = (ROOT / "results" / "variants" / "authors_code" / "AUTHORS_CSHARP.md").read_text()
    table = stored.split("\n## test3\n")[1]
    not_shown = [r for r in rows(table) if r[-1] == "not shown equivalent"]
    assert len(not_shown) == 1
    learner, method, metric, _, _, difference, margin, p, holm, _ = not_shown[0]
    assert (learner, method, metric) == ("model_based", "no_transfer", "step of the minimum")
    text = " ".join(section((ROOT / "README.md").read_text(), "The authors' own program").split())
    assert (f"{round(float(difference))} steps later than theirs, inside the margin of {margin}, "
            f"but 10 seeds cannot show it (TOST p {p}; no difference detected)") in text
    assert float(holm) >= 0.01


def test_the_readmes_sentence_on_the_controls_is_the_stored_one():
    """The README's ranges of the share of prediction's gain that is transfer, per learner over
    Figs. 3-5 (G1-scratch in claims.json), with their verdicts; the range of the controls' work
    against prediction's (every compute-matched claim's binding, the robot's too); the cells
    where the compute-matched control wins (G1-matched not reproduced) and the robot's
    R-scratch verdict; and the model-based controls' costs beside no transfer's."""
    records = [c for c in json.loads((ROOT / "results" / "claims.json").read_text())
               if c["config_variant"] == "paper"]
    text = " ".join(section((ROOT / "README.md").read_text(), "The paper's claims, checked").split())

    def span(values, f=".0%"):
        return f"{min(values):{f}}-{max(values):{f}}".replace("%-", "-")

    for learner, words, verdict in (
            ("q_learning", "With Q-learning the share of the gain that is transfer is",
             "negligible transfer"),
            ("model_based", "With the model-based learner", "transfer")):
        cells = [c for c in records if c["claim"] == "G1-scratch" and c["learner"] == learner]
        assert len(cells) == 3 and {c["verdict"] for c in cells} == {verdict}
        shares = span([c["transfer_share"]["share"] for c in cells])
        assert f"{words} {shares}" in text and f"(*{verdict}*)" in text, shares
    matched = [c for c in records if c["claim"] in ("G1-matched", "R-matched")]
    assert len(matched) == 7 and all(c["binding"]["binds"] for c in matched)
    assert f"Each control spends {span([c['binding']['ratio'] for c in matched])} of " \
           "prediction's work, so it binds" in text
    lost = [(c["env"], c["learner"]) for c in records
            if c["claim"] == "G1-matched" and c["verdict"] == "not reproduced"]
    assert lost == [("test2", "q_learning")] and "Dyna-Q beats prediction in test map 2" in text
    (robot,) = [c for c in records if c["claim"] == "R-scratch"]
    assert robot["verdict"] == "undecided" and "in the robot the share is undecided" in text
    costs = {c["env"]: c["comparisons"][0]["mean_b"] for c in matched
             if c["claim"] == "G1-matched" and c["learner"] == "model_based"}
    none = {c["env"]: c["comparisons"][0]["mean_b"] for c in records
            if c["claim"] == "G1" and c["learner"] == "model_based"}
    both = " against ".join(", ".join(f"{d[m]:,.0f}" for m in ("test1", "test2", "test3"))
                            for d in (costs, none))
    assert f"({both})" in text, both


INTERVAL = re.compile(r"-?[\d,.]+%? \[-?[\d,.]+%?, -?[\d,.]+%?\]")


@pytest.mark.parametrize("heading,report,least", [
    ("MiniGrid through Gymnasium", "minigrid/MINIGRID.md", 8),
    ("Beyond our own maps: generated grid worlds", "generated/GENERATED.md", 8),
    ("Why prediction harms the model-based learner's final policy: the mechanism study",
     "mb_mechanism/MB_MECHANISM.md", 3),
    ("The mechanism study on MiniGrid", "mb_mechanism_minigrid/MB_MECHANISM_MINIGRID.md", 2)])
def test_the_pooled_studies_numbers_of_docs_studies_are_the_reports(heading, report, least):
    """Every interval ("0.96 [0.95, 0.98]", "7% [4%, 16%]") and count of runs ("92 of its
    120") that docs/studies.md quotes from a pooled study stands in its report."""
    doc = " ".join(section((ROOT / "docs" / "studies.md").read_text(), heading).split())
    stored = (ROOT / "results" / "experiments" / report).read_text()
    quoted = INTERVAL.findall(doc)
    assert len(quoted) >= least
    for interval in quoted:
        assert interval in stored, interval
    for ended, runs in re.findall(r"(\d+) of its (\d+) runs end epsilon-optimal", doc):
        assert f"| {ended} of {runs} |" in stored
    for worse, pairs in re.findall(r"worse on (\d+) of (\d+) pairs", doc):
        assert f"| {worse} |" in stored  # a claim's count of pairs not reproduced


def test_the_readmes_sentence_on_the_mechanism_is_the_stored_one():
    """The README's reading of MB_MECHANISM.md: under the paper's way, counting once,
    retracting and the latest model, prediction's final greedy policy is worse than no
    transfer's on most pairs; exploring, it is worse on at most one."""
    text = " ".join(section((ROOT / "README.md").read_text(), "Beyond the paper").split())
    assert ("counting it once or retracting it does not help and exploring "
            "(`method.prediction.epsilon=0.05`) does") in text
    stored = json.loads((ROOT / "results" / "experiments" / "mb_mechanism"
                         / "comparisons.json").read_text())["comparisons"]
    worse = {}
    for c in stored:
        if c["claim"] == "final_gap":
            worse.setdefault(c["reading"], []).append(c["verdict"] == "not reproduced")
    for reading in ("paper", "once", "retract", "latest"):
        assert sum(worse[reading]) > len(worse[reading]) / 2, reading
    assert sum(worse["explore"]) <= 1


def _confident_targets():
    return json.loads((ROOT / "results" / "experiments" / "confident"
                       / "comparisons.json").read_text())["targets"]


def test_the_targets_table_of_docs_studies_is_the_stored_one():
    """Each cell of docs/studies.md's table of the confident study's targets, one column per
    reading, says what CONFIDENT.md's record does: met (yes), not met (no), not run, or not
    checked for that reading (–)."""
    text = section((ROOT / "docs" / "studies.md").read_text(),
                   "Knowing what it knows: the confident predicate")
    table = [r for r in rows(text) if r[0] == "target"][0], \
        [r for r in rows(text) if re.match(r"T\d:", r[0])]
    header, body = table
    stored = {(t["target"], t["reading"]): t for t in _confident_targets()}
    assert len(body) == len({t for t, _ in stored}) == 6
    for row in body:
        target = row[0].split(":")[0]
        for reading, cell in zip(header[1:], row[1:]):
            t = stored.get((target, reading))
            expected = ("–" if t is None else "not run" if t.get("evidence") == "not run"
                        else "yes" if t["met"] else "**no**")
            assert cell.startswith(expected), (target, reading, cell)


def test_the_readmes_advice_on_prediction_is_the_stored_one():
    """The README's advice. Model-based: kwik alone of the five readings passes every T1
    check of that learner and keeps at least 80% of the novel predicate's gain (T2), and under
    it no generated or MiniGrid pair ends with a worse final policy (T6 met), where the paper's
    way had the model-based learner worse on the counts it names. Q-learning: the prior fails
    T1 only for the model-based learner under query-time errors; for Q-learning it alone of the
    five readings passes every T1 check, and keeps the share of the novel predicate's gain it
    names."""
    text = " ".join(section((ROOT / "README.md").read_text(), "Beyond the paper").split())
    targets = {(t["target"], t["reading"]): t for t in _confident_targets()}
    readings = ("novel", "authors_code", "confident", "prior", "kwik")
    assert {r for _, r in targets} == set(readings) and "five readings" in text

    def learner_ok(target, reading, learner):  # (T2 has no row for novel, its yardstick)
        t = targets.get((target, reading))
        checks = [c for c in t["checks"] if c["learner"] == learner] if t else []
        return bool(checks) and all(c["ok"] for c in checks)
    for reading in readings:
        mb_ok = learner_ok("T1", reading, "model_based") and learner_ok("T2", reading,
                                                                      "model_based")
        assert mb_ok == (reading == "kwik"), reading
    assert "method.prediction.knownness=kwik" in text
    assert targets["T6", "kwik"]["met"] and targets["T6", "kwik"]["met_holm"]
    novel = targets["T6", "novel"]["per_learner"]
    worse = re.search(r"the paper's way: (\d+) of (\d+) and (\d+) of (\d+)", text).groups()
    assert [int(x) for x in worse] == [novel["generated model_based"]["worse"],
                                       novel["generated model_based"]["pairs"],
                                       novel["minigrid model_based"]["worse"],
                                       novel["minigrid model_based"]["pairs"]]
    failing = [c for c in targets["T1", "prior"]["checks"] if not c["ok"]]
    assert failing and all((c["learner"], c["part"]) == ("model_based", "query_errors")
                           for c in failing)
    for reading in readings:
        q_ok = all(c["ok"] for c in targets["T1", reading]["checks"]
                   if c["learner"] == "q_learning")
        assert q_ok == (reading == "prior"), reading
    kept = re.search(r"at (\d+)% of the novel predicate's gain", text).group(1)
    shares = [c["kept"] for c in targets["T2", "prior"]["checks"] if c["learner"] == "q_learning"]
    assert all(round(100 * k) == int(kept) for k in shares)


def test_the_readmes_dose_response_answer_is_the_stored_report():
    """The README's answer of the dose-response study is its report's, sentence for sentence,
    and shows its figure."""
    report = " ".join((ROOT / "results" / "experiments" / "dose" / "DOSE.md").read_text().split())
    text = " ".join(section((ROOT / "README.md").read_text(), "Beyond the paper").split())
    answer = re.search(r"\*\*Where transfer comes from\.\*\* (.*?) \(\[DOSE\.md\]", text).group(1)
    sentences = re.findall(r"[^.]*?: transfer shown in [^;]*; after [^:]*: [^.]*\.", answer)
    assert len(sentences) == 2
    assert all(s.strip() in report for s in sentences)
    assert "(results/experiments/dose/dose.png)" in text


def test_the_dose_response_reading_of_docs_studies_is_the_stored_table():
    """docs/studies.md's reading of the dose-response table: every Q-learning cell negligible;
    the model-based shares from 1,000 training steps on, over the maps with lava (same,
    sparse_walls) and without it (no_lava), as the ranges the text gives; mirrored: no gain."""
    table = section((ROOT / "results" / "experiments" / "dose" / "DOSE.md").read_text(),
                    "Dose-response")
    cells = {(r[0], r[1]): r[2:] for r in rows(table)[2:]}
    assert all(c.endswith("negligible transfer") for k, cs in cells.items() if k[0] == "Q"
               for c in cs)
    doses = [int(v.replace(",", "")) for v in rows(table)[0][2:]]

    def shares(line):
        return [int(c.split("%")[0]) for d, c in zip(doses, cells["MB", line]) if d >= 1000]
    lava = shares("same") + shares("sparse_walls")
    text = " ".join((ROOT / "docs" / "studies.md").read_text().split())
    assert f"{min(lava)}-{max(lava)}% from 1,000 training steps on" in text
    assert f"without lava it is {min(shares('no_lava'))}-{max(shares('no_lava'))}%" in text
    assert all("no gain" in c for c in cells["MB", "mirrored"][1:])
    assert not any(c.endswith(" transfer") and not c.endswith("negligible transfer")
                   for c in cells["MB", "no_lava"])  # never shown above the minimum
