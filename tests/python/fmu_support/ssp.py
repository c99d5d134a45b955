"""Writes an SSP 1.0 package (a zip with SystemStructure.ssd and the FMUs under resources/) for
`fmpy.ssp.simulation.simulate_ssp`.

`write_ssp(path, components, connections, parameters)`:
* components: {name: (fmu_path, [(connector, kind, type)])}, kind 'input' or 'output', type 'Real',
  'Integer' or 'Boolean'. Declare every input a component has that the run needs: fmpy sets each declared
  input from its connector every step (0 until a connection writes it), and leaves undeclared ones alone.
* connections: [(start_component, start_connector, end_component, end_connector)].
* parameters: {"component.variable": (type, value)} written as the top-level system's inline
  ParameterBinding (ssv:ParameterSet), names relative to the system; `parameter_set(path)` reads it back
  as the object simulate_ssp's `parameter_set` takes (fmpy applies it after setupExperiment and before
  initialization; an Enumeration is given as ssv:Integer with the item's value, which fmpy sets with
  fmi2SetInteger).
"""

import xml.etree.ElementTree as ET
import zipfile

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
for _p, _u in NS.items():
    ET.register_namespace(_p, _u)


def _q(prefix, tag):
    return f"{{{NS[prefix]}}}{tag}"


def write_ssp(path, components, connections, parameters=None, name="cosim"):
    root = ET.Element(_q("ssd", "SystemStructureDescription"), {"version": "1.0", "name": name})
    system = ET.SubElement(root, _q("ssd", "System"), {"name": "root"})
    if parameters:
        bindings = ET.SubElement(system, _q("ssd", "ParameterBindings"))
        binding = ET.SubElement(bindings, _q("ssd", "ParameterBinding"))
        values = ET.SubElement(binding, _q("ssd", "ParameterValues"))
        pset = ET.SubElement(values, _q("ssv", "ParameterSet"), {"version": "1.0", "name": "parameters"})
        params = ET.SubElement(pset, _q("ssv", "Parameters"))
        for pname, (ptype, value) in parameters.items():
            p = ET.SubElement(params, _q("ssv", "Parameter"), {"name": pname})
            v = repr(float(value)) if ptype == "Real" else (str(bool(value)).lower() if ptype == "Boolean" else str(int(value)))
            ET.SubElement(p, _q("ssv", ptype), {"value": v})
    elements = ET.SubElement(system, _q("ssd", "Elements"))
    files = {}
    for cname, (fmu_path, connectors) in components.items():
        source = f"resources/{cname}.fmu"
        files[source] = fmu_path
        comp = ET.SubElement(
            elements, _q("ssd", "Component"), {"name": cname, "source": source, "type": "application/x-fmu-sharedlibrary"}
        )
        conns = ET.SubElement(comp, _q("ssd", "Connectors"))
        for cn, kind, ctype in connectors:
            c = ET.SubElement(conns, _q("ssd", "Connector"), {"name": cn, "kind": kind})
            ET.SubElement(c, _q("ssc", ctype))
    links = ET.SubElement(system, _q("ssd", "Connections"))
    for a, ac, b, bc in connections:
        ET.SubElement(
            links, _q("ssd", "Connection"), {"startElement": a, "startConnector": ac, "endElement": b, "endConnector": bc}
        )
    xml = ET.tostring(root, encoding="UTF-8", xml_declaration=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", xml)
        for arc, src in files.items():
            z.write(src, arc)
    return path


def parameter_set(path):
    """The top-level ParameterSet of an .ssp written by write_ssp (None if it has none)."""
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(path))
    for binding in ssd.system.parameterBindings:
        for values in binding.parameterValues:
            return values
    return None
