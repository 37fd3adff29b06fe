"""Snakemake's native report: every figure of the pipeline is a report() output with a caption file
and a category, and the captions and the workflow description render (Jinja, then
reStructuredText, as ``snakemake --report`` does) with the full and the reduced configuration.
Building the report itself is in tests/workflow/test_reduced_reproduction.py (slow tier, CI)."""

import io
import re
from types import SimpleNamespace

import jinja2
import pytest
import yaml
from docutils.core import publish_parts

from tests.workflow.test_reruns import REPOSITORY

RULES = sorted((REPOSITORY / "workflow" / "rules").glob("*.smk"))
REPORTED = re.compile(
    r'report\(\s*"results/figures/(?P<figure>\w+)\.png",\s*caption="\.\./report/(?P<caption>\w+)\.rst",'
    r'\s*category="(?P<category>[^"]+)"'
)
CONFIGS = {
    "full": REPOSITORY / "workflow" / "config" / "config.yaml",
    "reduced": REPOSITORY / ".test" / "config" / "config.yaml",
}
STUDY_FIGURES = {"fig03_wheelset_bending": 3, "fig07_vertical_force": 7, "fig08_force_psd": 8,
                 "fig09_contact_position": 9, "fig10_lateral_creepage": 10, "fig11_white_noise_spectra": 11,
                 "fig12_track_modes": 12}  # fmt: skip


def reported_figures():
    return {m["figure"]: m.groupdict() for path in RULES for m in REPORTED.finditer(path.read_text())}


def render(path, config):
    """A caption as Snakemake renders it, with undefined names an error instead of empty text."""
    env = jinja2.Environment(trim_blocks=True, lstrip_blocks=True, undefined=jinja2.StrictUndefined)
    text = env.from_string(path.read_text()).render(snakemake=SimpleNamespace(config=config))
    errors = io.StringIO()  # docutils warnings and errors (report_level 2: warnings and above)
    html = publish_parts(text, writer="html", settings_overrides={"report_level": 2, "warning_stream": errors})
    return " ".join(text.split()), html["html_body"], errors.getvalue()


def test_every_figure_of_rule_all_is_reported_with_a_caption_and_a_category():
    targets = set(re.findall(r'"results/figures/(\w+)\.png"', (REPOSITORY / "Snakefile").read_text()))
    reported = reported_figures()
    assert targets and targets == set(reported)
    for figure, entry in reported.items():
        assert entry["caption"] == figure and (REPOSITORY / "workflow" / "report" / f"{figure}.rst").is_file()
    categories = {entry["category"] for entry in reported.values()}
    assert categories == {"FE", "Contact", "Track", "Study figures", "Sweep", "Vehicle"}


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_captions_and_description_render_with_the_config(name):
    config = yaml.safe_load(CONFIGS[name].read_text())
    for figure in reported_figures():
        text, html, errors = render(REPOSITORY / "workflow" / "report" / f"{figure}.rst", config)
        assert not errors and "{{" not in html, (figure, errors)
        if figure in STUDY_FIGURES:  # which figure of the study it reproduces
            assert f"Reproduces **figure {STUDY_FIGURES[figure]}** of the study" in text
    text, html, errors = render(REPOSITORY / "workflow" / "report" / "workflow.rst", config)
    assert not errors
    assert f"{len(config['cases'])} simulation cases" in text
    assert 'href="report.html"' in html  # the reproduction report, beside the native one
    assert 'report: "workflow/report/workflow.rst"' in (REPOSITORY / "Snakefile").read_text()
