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
    seed-unstable, R4's no-benefit reading where there is one, and the authors_code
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


PAIR_CLAIMS = ("G1", "final", "optimal_sooner")  # cost, final reward, convergence
SWEEP_METRICS = ("cost_of_learning", "final_cumulative_reward", "convergence_step")


def _pairs_on_all_three(study, reading, learner):
    """(pairs, pairs better than no transfer on all three claims, pairs worse on any) of a
    pairs study's stored comparisons."""
    by = {}
    for c in json.loads((ROOT / "results" / "experiments" / study / "comparisons.json")
                        .read_text())["comparisons"]:
        if c["claim"] in PAIR_CLAIMS and (c["reading"], c["learner"]) == (reading, learner):
            by.setdefault(c["pair"], []).append(c["verdict"])
    assert all(len(v) == 3 for v in by.values()) and by
    return (len(by), sum(all(v == "reproduced" for v in vs) for vs in by.values()),
            sum(any(v == "not reproduced" for v in vs) for vs in by.values()))


def test_the_readmes_advice_on_prediction_is_the_stored_one():
    """The README's advice, from the stored studies. Under errors (the confident study's error
    cells, 0% left out): the error cells in which each reading is worse than no transfer on
    one of the three metrics or more, per learner. The choice (the generated study): per
    learner, the reading with the most pairs better on all three and worse on none, and its
    counts. The check (the advice study, held-out pairs): each choice worse on no pair, the
    counts better on all three, and the novel predicate's worse pairs for the model-based
    learner."""
    text = " ".join(section((ROOT / "README.md").read_text(), "Beyond the paper").split())
    para = re.search(r"\*\*Which prediction to use\*\*(.*?)## Where to read on",
                     text + " ## Where to read on").group(1)
    stored = json.loads((ROOT / "results" / "experiments" / "confident" /
                         "comparisons.json").read_text())["comparisons"]
    worse, cells = {}, {}
    for c in stored:
        if c["part"] == "robot" or c["x"] == 0:
            continue
        k = (c["predicate"], c["learner"])
        cells[k] = cells.get(k, 0) + 1
        worse[k] = worse.get(k, 0) + any(c[m]["ci_high"] < 0 for m in SWEEP_METRICS)
    readings = {r for r, _ in cells}
    assert len(readings) == 5 and "five readings" in para
    mb = {worse[r, "model_based"] for r in readings}
    q = sorted(worse[r, "q_learning"] for r in readings)
    n = {cells[k] for k in cells}
    assert len(n) == 1 and mb == {n.pop()} == {9}
    assert f"in 9 of 9 error cells with the model-based learner, in {q[0]} to {q[-1]} of 9 " \
           "with Q-learning" in para
    # the generated study: the model-based choice is the one reading with the most pairs
    # better on all three and worse on none; with Q-learning every reading is worse on none
    readings = ("q_gamma0", "authors_code", "confident", "prior", "kwik")  # q_gamma0: novel
    mb = {r: _pairs_on_all_three("generated", r, "model_based") for r in readings}
    safe = {r: s for r, s in mb.items() if s[2] == 0}
    best = max(s[1] for s in safe.values())
    assert [r for r, s in safe.items() if s[1] == best] == ["kwik"]
    assert "method.prediction.knownness=kwik" in para
    assert f"(better on all three in {best} of {mb['kwik'][0]}, worse on none; the paper's " \
           f"novel predicate worse on {mb['q_gamma0'][2]})" in para
    q = {r: _pairs_on_all_three("generated", r, "q_learning") for r in readings}
    assert all(s[2] == 0 for s in q.values())
    lo, hi = min(s[1] for s in q.values()), max(s[1] for s in q.values())
    assert f"Q-learning, any reading (worse on none, better in {lo} to {hi})" in para
    # the held-out check (the advice study)
    held = {(r, lr): _pairs_on_all_three("advice", r, lr)
            for r in ("novel", "prior", "kwik") for lr in ("model_based", "q_learning")}
    assert f"On {held['kwik', 'model_based'][0]} held-out pairs" in para
    assert held["kwik", "model_based"][2] == 0
    assert f"kwik is worse on none (better in {held['kwik', 'model_based'][1]}) and the novel " \
           f"predicate worse on {held['novel', 'model_based'][2]} with the model-based" in para
    assert held["novel", "q_learning"][2] == held["prior", "q_learning"][2] == 0
    assert "method.prediction.prior=pseudo_counts` are worse on none (better in " \
           f"{held['novel', 'q_learning'][1]} and {held['prior', 'q_learning'][1]})" in para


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


def test_the_readmes_tuned_verdicts_are_the_stored_ones():
    """The README's paragraph on the tuned variant: how many grid cells move (claims.moved over
    claims.json), that G1 holds in every tuned cell, how many G2 cells are not reproduced, and
    that G3 moves in every cell, each counted from the stored claims."""
    from predtransfer.analysis.claims import moved
    stored = json.loads((ROOT / "results" / "claims.json").read_text())
    paper = [c for c in stored if c["config_variant"] == "paper"]
    tuned = [c for c in stored if c["config_variant"] == "tuned"]
    text = " ".join(section((ROOT / "README.md").read_text(), "The paper's claims, checked")
                    .split())
    para = re.search(r"\*\*Under tuned values\*\*(.*?)\*\*Against the optimum", text).group(1)
    cells = [c for c in paper if (c["claim"], c["figure"], c["learner"]) in
             {(t["claim"], t["figure"], t["learner"]) for t in tuned}]
    assert f"{len(moved(paper, tuned))} of the {len(cells)} grid cells change verdict" in para

    def of(claim, verdict=None):
        cs = [t for t in tuned if t["claim"] == claim]
        return sum(verdict is None or t["verdict"] == verdict for t in cs), len(cs)
    assert of("G1", "reproduced") == (6, 6) and "G1 holds in all 6 cells" in para
    n, total = of("G2", "not reproduced")
    assert f"G2 is not reproduced in {n} of {total}" in para
    g3 = [c for c, _ in moved(paper, tuned) if c["claim"] == "G3"]
    assert len(g3) == of("G3")[1] == 6 and "G3 turns over in all 6" in para
    assert all(t["verdict"] == ("reproduced" if t["learner"] == "q_learning" else
                                "not reproduced") for t in tuned if t["claim"] == "G3")


def test_the_tuned_variant_is_the_tuning_study_s_picks():
    """conf/variant/tuned.yaml is the file the tuning study wrote from its stored trials."""
    assert (ROOT / "conf" / "variant" / "tuned.yaml").read_text() == \
        (ROOT / "results" / "experiments" / "tuning" / "tuned.yaml").read_text()


def test_the_readings_counts_of_docs_studies_are_the_stored_table():
    """docs/studies.md's count of the verdicts each reading moves is READINGS.md's table."""
    table = section((ROOT / "results" / "experiments" / "readings" / "READINGS.md").read_text(),
                    "How many verdicts each reading moves")
    stored = {r[0]: int(r[1]) for r in rows(table)[2:]}
    named = {"the literal predicate": "predicate_literal", "Q init 0": "q_init_0",
             "the authors' predicate": "predicate_authors_code", "t_a = 0": "t_a_0",
             "t_a = 5": "t_a_5", "the latest model": "model_latest",
             "the sample-mean predictor": "predictor_sample_mean",
             "a predicted backup": "predicted_backup", "probability weights": "weight_probability",
             "shared features set on arrival": "shared_features_on_arrival",
             "the goal as an absorbing cell": "goal_absorbing",
             "the cap counted in Q values": "cap_q_values"}
    assert set(named.values()) == set(stored)
    text = " ".join((ROOT / "docs" / "studies.md").read_text().split())
    bullet = re.search(r"How many of the 24 verdicts each reading moves \(READINGS.md names "
                       r"them\): (.*?): the goal's", text).group(1)
    for words, reading in named.items():
        assert re.search(rf"{re.escape(words)} {stored[reading]}\b", bullet), (words, bullet)


def test_experiments_md_reads_as_answers():
    """Each study's entry in the committed index: its verdict in at most three sentences,
    then one table or one figure, and the same verdict at the head of its own report."""
    text = (ROOT / "results" / "experiments" / "EXPERIMENTS.md").read_text()
    entries = text.split("\n## ")[1:]
    assert len(entries) == len(list((ROOT / "experiments").glob("*.yaml")))
    for entry in entries:
        name = entry.splitlines()[0]
        verdict = re.search(r"\*\*Verdict\.\*\* (.*)", entry).group(1)
        assert len(re.findall(r"[.?!](?:\s|$)", verdict)) <= 3, name
        after = entry.split(verdict, 1)[1]
        shown = ([line for line in after.splitlines() if line.startswith("![")],
                 any(line.startswith("|") for line in after.splitlines()))
        assert (len(shown[0]) == 1) != shown[1], name  # a figure or a table, not both
        report = (ROOT / "results" / "experiments" / name / f"{name.upper()}.md").read_text()
        assert f"**Verdict.** {verdict}" in report, name


def test_the_design_document_tables_are_the_declared_faces():
    """docs/design.md's face tables name every member a domain and a learner module must or
    may have (envs.FACE, METRICS, OPTIONAL; learners.FACE), and no member that is not one,
    and it names every learner of LEARNERS: a face changed in code is changed there too."""
    from predtransfer import envs, learners
    text = (ROOT / "docs" / "design.md").read_text()

    def members(heading):
        body = text.split(f"\n### {heading}\n", 1)[1].split("\n### ", 1)[0]
        return {re.split(r"[(`]", name)[0] for row in rows(body)[2:]
                for name in re.findall(r"`([^`]+)`", row[0])}
    assert members("An environment family") == {*envs.FACE, "METRICS", *envs.OPTIONAL}
    assert members("A learner") == set(learners.FACE)
    for name in learners.LEARNERS:
        assert f"`{name}`" in text, name
