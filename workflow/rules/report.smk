# The report's landing text (workflow/report/workflow.rst, the `report:` directive of the
# Snakefile) opens on the study's figures: `.. reportfigure:: <path>` is docutils' figure with the
# image embedded as a data URI, so that the report stays one self-contained file. (Snakemake's
# own `embeddedfigure` leaves the path as it is: its data URI is set after the node is built.)
import base64
import mimetypes
import os

from docutils.parsers.rst import directives as rst_directives
from docutils.parsers.rst.directives.images import Figure as RstFigure


class ReportFigure(RstFigure):
    """A figure whose image (a path from the working directory) is embedded as a data URI."""

    def run(self):
        path = self.arguments[0]
        if not os.path.isfile(path):
            raise self.error(f"reportfigure: no file {path}")
        mime = mimetypes.guess_type(path)[0] or "application/octet-stream"
        with open(path, "rb") as image:
            data = base64.b64encode(image.read()).decode("ascii")
        self.arguments[0] = f"data:{mime};base64,{data}"
        return super().run()


rst_directives.register_directive("reportfigure", ReportFigure)
