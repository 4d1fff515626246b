"""The modelDescription.xml sources pass fmpy's validation (schema and consistency).

fmpy validate reads the XML only and never loads the binary, so this proves the XML alone;
the FMU tests that load and run the archives are separate."""
import re
import zipfile

import pytest
from fmpy.validation import validate_fmu

from conftest import ROOT


@pytest.mark.parametrize("version", ["fmi2", "fmi3", "SccSlumpFlow-fmi2", "SccSlumpFlow-fmi3"])
def test_model_description_source_validates(tmp_path, version):
    archive = tmp_path / f"{version}.fmu"
    with zipfile.ZipFile(archive, "w") as z:
        z.write(ROOT / "modelDescription" / f"{version}.xml", "modelDescription.xml")
    assert validate_fmu(str(archive)) == []


def test_a_broken_description_is_caught(tmp_path):
    """The check can fail: an input without a start value is reported."""
    xml = (ROOT / "modelDescription" / "fmi2.xml").read_text()
    broken = re.sub(r'<Real start="[^"]*" unit="Pa"/>', '<Real unit="Pa"/>', xml, count=1)
    assert broken != xml, "the yield stress input has a start value to remove"
    archive = tmp_path / "broken.fmu"
    with zipfile.ZipFile(archive, "w") as z:
        z.writestr("modelDescription.xml", broken)
    assert validate_fmu(str(archive)) != []
