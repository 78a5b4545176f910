"""What the toolkit shows: publication tables, figures, notebook displays, the explorer.

* :mod:`.tables`, :mod:`.mixture_table`: LaTeX (booktabs + siunitx), CSV and Markdown;
* :mod:`.plots`, :mod:`.plots_cooling`: the figures of docs/ and of papers;
* :mod:`.notebook`: Jupyter displays and DataFrames (pure functions of the objects);
* :mod:`.explore`, :mod:`.explore_widgets`: the interactive bounds explorer;
* :mod:`.explore_html`: the explorer as one self-contained HTML page (Bokeh, the ``[web]`` extra);
* :mod:`.apidoc`: docs/api.md, generated from the docstrings.
"""

__all__: list[str] = []
