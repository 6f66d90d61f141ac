"""toolphys.errors: the data an error carries are declared constructor arguments."""

import inspect
import pickle

from toolphys.errors import SimulationError, ToolphysError
from toolphys.sim.trace import Trace


def test_a_simulation_error_declares_its_partial_trace():
    parameter = inspect.signature(SimulationError).parameters["trace"]
    assert parameter.kind is inspect.Parameter.KEYWORD_ONLY and parameter.default is None
    assert "trace" in SimulationError.__annotations__ and "trace :" in SimulationError.__doc__
    assert SimulationError("before the run").trace is None
    trace = Trace({"task": "walnut"})
    error = SimulationError("step 3 (t = 0.0030 s): Newton did not converge", trace=trace)
    assert error.trace is trace and str(error) == "step 3 (t = 0.0030 s): Newton did not converge"
    assert isinstance(error, ToolphysError) and isinstance(error, RuntimeError)
    # a process pool sends it back pickled: message and trace both survive
    back = pickle.loads(pickle.dumps(error))
    assert str(back) == str(error) and back.trace.meta == {"task": "walnut"}

