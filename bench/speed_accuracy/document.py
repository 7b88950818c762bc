"""The report's content, independent of its form: sections of text,
tables, plots and image comparisons; written as REPORT.md, index.html and
one CSV file per table.

The page's style sheet and script are src/validate/page_assets.html, the
same file the library embeds for `dropref validate --html`: one source for
both pages.
"""
import csv
import html
import math
import os

from .runner import Timing


class Missing:
    """A cell that has no value, and says why ("not built in this tree")."""

    def __init__(self, why):
        self.why = why

    def __str__(self):
        return self.why


def g(value, digits=3):
    """A number for a sentence: 3 significant digits."""
    return cell_text(value, digits)


def cell_text(value, digits=4):
    """How a cell reads in the tables."""
    if value is None:
        return "–"
    if isinstance(value, Missing):
        return value.why
    if isinstance(value, Timing):
        return value.text(digits=3)
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "–"
        if value == 0:
            return "0"
        if math.isinf(value):
            return "∞" if value > 0 else "−∞"
        return f"{value:.{digits}g}"
    return str(value)


class Table:
    """Columns, rows and the CSV it is saved as. A Timing cell becomes three
    CSV columns (median, min, max); `pareto` marks rows (by index) on the
    Pareto front of the table's plot."""

    def __init__(self, name, columns, rows=None, caption=""):
        self.name = name  # the CSV file name, without .csv
        self.columns = list(columns)
        self.rows = rows or []
        self.caption = caption
        self.pareto = set()

    def add(self, *cells):
        assert len(cells) == len(self.columns), (self.name, cells)
        self.rows.append(list(cells))

    def write_csv(self, directory):
        path = os.path.join(directory, self.name + ".csv")
        header = []
        timing_cols = set()
        for i, c in enumerate(self.columns):
            if any(isinstance(r[i], Timing) for r in self.rows):
                timing_cols.add(i)
                header += [c + " (median)", c + " (min)", c + " (max)"]
            else:
                header.append(c)
        with open(path + ".tmp", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            for r in self.rows:
                out = []
                for i, v in enumerate(r):
                    if i in timing_cols:
                        if isinstance(v, Timing):
                            out += [repr(v.median), repr(v.min), repr(v.max)]
                        else:
                            out += [cell_text(v)] * 3
                    elif isinstance(v, float):
                        out.append(repr(v))
                    else:
                        out.append(cell_text(v))
                w.writerow(out)
        os.replace(path + ".tmp", path)
        return path


class Plot:
    def __init__(self, file, caption):
        self.file = file  # relative to the report folder
        self.caption = caption
        # what it shows, as data (bench/speed_accuracy/plot_data.py)
        self.data = os.path.splitext(file)[0] + ".json"


class Comparison:
    """Reference / test / heatmap, side by side (PNG paths relative to the
    report folder)."""

    def __init__(self, title, reference, test, heatmap, reference_label, test_label, note=""):
        self.title = title
        self.reference = reference
        self.test = test
        self.heatmap = heatmap
        self.reference_label = reference_label
        self.test_label = test_label
        self.note = note


class Bullets(list):
    """A list of one-line items."""


class Section:
    def __init__(self, key, title, intro=""):
        self.key = key
        self.title = title
        self.intro = intro  # paragraphs, separated by blank lines
        self.items = []  # Table, Plot, Comparison or str (a paragraph)
        self.headlines = []  # one-line findings, gathered at the report's top

    def headline(self, text):
        self.headlines.append(text)

    def text(self, paragraph):
        self.items.append(paragraph)

    def bullets(self, lines):
        self.items.append(Bullets(lines))

    def table(self, table):
        self.items.append(table)
        return table

    def plot(self, plot):
        if plot is not None:
            self.items.append(plot)

    def compare(self, comparison):
        self.items.append(comparison)

    def tables(self):
        return [i for i in self.items if isinstance(i, Table)]


# ---- inline markup ---------------------------------------------------------------
# Paragraphs are written in a small subset of markdown: `code` and **bold**.

def _inline_html(text):
    out = []
    parts = text.split("`")
    for k, part in enumerate(parts):
        if k % 2 == 1:
            out.append("<code>" + html.escape(part) + "</code>")
        else:
            bits = part.split("**")
            for j, b in enumerate(bits):
                e = html.escape(b)
                out.append("<strong>" + e + "</strong>" if j % 2 == 1 else e)
    return "".join(out)


# ---- REPORT.md ---------------------------------------------------------------------

def _row_texts(row):
    """The cells of a row as text; a Missing cell that repeats the one
    before it reads "–" (the reason is said once per row)."""
    out = []
    for i, v in enumerate(row):
        if isinstance(v, Missing) and i > 0 and isinstance(row[i - 1], Missing) \
                and row[i - 1].why == v.why:
            out.append("–")
        else:
            out.append(cell_text(v))
    return out


def write_markdown(path, title, preamble, sections):
    lines = [f"# {title}", ""]
    for p in preamble:
        lines += [p, ""]
    lines += ["Contents: " + ", ".join(f"[{s.title}](#{s.key})" for s in sections), ""]
    for s in sections:
        lines += [f'<a id="{s.key}"></a>', "", f"## {s.title}", ""]
        for p in filter(None, s.intro.split("\n\n")):
            lines += [p.strip(), ""]
        for item in s.items:
            if isinstance(item, Bullets):
                lines += ["- " + b for b in item] + [""]
            elif isinstance(item, str):
                lines += [item, ""]
            elif isinstance(item, Table):
                if item.caption:
                    lines += [f"*{item.caption}* (`{item.name}.csv`)", ""]
                lines.append("| " + " | ".join(c.replace("|", "\\|") for c in item.columns) +
                             " |")
                lines.append("|" + "---|" * len(item.columns))
                for r, row in enumerate(item.rows):
                    cells = [c.replace("|", "\\|") for c in _row_texts(row)]
                    if r in item.pareto:
                        cells[0] = "★ " + cells[0]
                    lines.append("| " + " | ".join(cells) + " |")
                lines.append("")
            elif isinstance(item, Plot):
                lines += [f"![{item.caption}]({item.file})", "",
                          f"*{item.caption}* (data: [{item.data}]({item.data}))", ""]
            elif isinstance(item, Comparison):
                lines += [f"**{item.title}** — reference: {item.reference_label} "
                          f"([{item.reference}]({item.reference})), test: {item.test_label} "
                          f"([{item.test}]({item.test})), |test − reference|: "
                          f"[{item.heatmap}]({item.heatmap})", ""]
                if item.note:
                    lines += [item.note, ""]
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(path + ".tmp", path)


# ---- index.html --------------------------------------------------------------------

def page_assets(source_root):
    """The shared <style> and <script> (src/validate/page_assets.html)."""
    with open(os.path.join(source_root, "src", "validate", "page_assets.html")) as f:
        return f.read()


def _html_table(t):
    out = ['<div class="dr-wide"><table class="dr-table">']
    if t.caption:
        out.append(f"<caption>{_inline_html(t.caption)} "
                   f'(<a href="{html.escape(t.name)}.csv">{html.escape(t.name)}.csv</a>)'
                   "</caption>")
    out.append("<tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in t.columns) + "</tr>")
    for r, row in enumerate(t.rows):
        cls = ' class="dr-pareto"' if r in t.pareto else ""
        cells = []
        for v, raw in zip(row, _row_texts(row)):
            text = html.escape(raw)
            if isinstance(v, Missing):
                cells.append(f'<td class="dr-missing">{text}</td>')
            elif text == "PASS":
                cells.append(f'<td class="dr-pass">{text}</td>')
            elif text == "FAIL":
                cells.append(f'<td class="dr-fail">{text}</td>')
            else:
                cells.append(f"<td>{text}</td>")
        out.append(f"<tr{cls}>" + "".join(cells) + "</tr>")
    out.append("</table></div>")
    return "\n".join(out)


def comparison_html(c):
    """The three pictures; the first flips between reference and test."""
    e = html.escape
    return (f'<h3>{e(c.title)}</h3>\n<div class="dr-compare">\n'
            f'<figure><img class="dr-flip" src="{e(c.reference)}" data-flip="{e(c.test)}" '
            f'data-label="reference: {e(c.reference_label)}" '
            f'data-flip-label="test: {e(c.test_label)}" alt="reference: {e(c.reference_label)}">'
            f'<figcaption><span class="dr-flip-label">reference: {e(c.reference_label)}</span>'
            f" (click to flip)</figcaption></figure>\n"
            f'<figure><img src="{e(c.test)}" alt="test: {e(c.test_label)}">'
            f"<figcaption>test: {e(c.test_label)}</figcaption></figure>\n"
            f'<figure><img src="{e(c.heatmap)}" alt="|test - reference|">'
            f"<figcaption>|test − reference| (beauty, log scale)</figcaption></figure>\n"
            "</div>" + (f'\n<p class="dr-note">{_inline_html(c.note)}</p>' if c.note else ""))


def write_html(path, title, preamble, sections, assets):
    e = html.escape
    body = [f"<h1>{e(title)}</h1>"]
    body += [f"<p>{_inline_html(p)}</p>" for p in preamble]
    body.append('<nav class="dr-toc">' +
                "".join(f'<a href="#{s.key}">{e(s.title)}</a>' for s in sections) + "</nav>")
    for s in sections:
        body.append(f'<h2 id="{s.key}">{e(s.title)}</h2>')
        body += [f"<p>{_inline_html(p.strip())}</p>" for p in filter(None, s.intro.split("\n\n"))]
        for item in s.items:
            if isinstance(item, Bullets):
                body.append("<ul>" + "".join(f"<li>{_inline_html(b)}</li>" for b in item) +
                            "</ul>")
            elif isinstance(item, str):
                body.append(f"<p>{_inline_html(item)}</p>")
            elif isinstance(item, Table):
                body.append(_html_table(item))
            elif isinstance(item, Plot):
                body.append(f'<figure class="dr-plot"><img src="{e(item.file)}" '
                            f'alt="{e(item.caption)}"><figcaption>{_inline_html(item.caption)}'
                            f' (data: <a href="{e(item.data)}">{e(item.data)}</a>)'
                            "</figcaption></figure>")
            elif isinstance(item, Comparison):
                body.append(comparison_html(item))
    body.append('<div id="dr-page-status" data-state="loading"></div>')
    text = ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{e(title)}</title>\n{assets}\n</head>\n<body>\n" + "\n".join(body) +
            "\n</body>\n</html>\n")
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)
