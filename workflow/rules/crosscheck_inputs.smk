# Named input functions of the cross-check stage (functions only; rules in crosscheck.smk).


def hertz_law(wildcards):
    """The settings' changes of the Hertz cross-check: dem.contact.law = hertz."""
    return {"dem.contact.law": "hertz"}
