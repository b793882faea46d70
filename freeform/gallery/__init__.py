"""``freeform gallery``: the paper's figures that the method makes, regenerated as a set.

``figures`` is the table (what each figure is and the options that make it), ``commands`` the
exact command line of each, ``folder`` the output folder (what may be written where, the
manifest), ``run`` makes one figure and measures its numbers, ``index`` writes the page, and
``make`` does all of it.
"""
