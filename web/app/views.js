// Every view of the page, imported once: each module calls registerView (router.js) when it is
// loaded. Add a view by adding its import here; the order below is the routes' matching order.
import './tuning/view.js';
import './help/view.js';
// Patients, history and comparison, the session report, the blinded A/B assessment.
import './patients/view.js';
import './history/view.js';
import './report/view.js';
import './assessment/view.js';
