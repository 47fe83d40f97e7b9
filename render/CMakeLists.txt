# The OSMesa renderer: written with its own issue.
