// Thruster failures and the capability rose in the page: the Fail-a-thruster experiment's link
// fails u1 at 330 s, the rose of the thrusters now shrinks abeam from 800 to the pseudo-inverse's
// 383 kN (dpLab.capability(), the Capability panel's figures) and the optimal allocation, chosen
// while it runs, brings it to 600 kN; the ship is pushed off with the one and held with the other.
import { test, expect } from './lab.mjs';

const abeamKn = async (T) => Math.round(JSON.parse(await T.call('capability')).now_n[9] / 1e3);
const offsetM = (s) => Math.hypot(s.eta[0] - s.eta_star[0], s.eta[1] - s.eta_star[1]);

test('a failure shrinks the rose of the thrusters now, and the optimal allocation widens it', async ({ app: T }) => {
  // The experiment's set-up, with one set-point (paper1 moves it at 500 s, which a state read
  // late at 100× would see as drift).
  const link = '#preset=paper1&setpoint=10,20,30&thrusters.model=limited&load.d0=0,500000,0&estimator.washout_rad_s=0.05'
    + '&thrusters.failures=%5B%5B330,1,%22off%22%5D%5D&t=300&speed=0';
  expect(await T.call('open', link)).toBe('');
  expect(await abeamKn(T), 'intact abeam').toBe(800);
  await T.call('speed', 100); // opened paused (speed=0), so that the rose is read before 330 s
  await T.waitState((s) => s.t > 332, 'past the failure at 330 s');
  expect(await abeamKn(T), 'u1 off, pseudo-inverse').toBe(383);
  const lost = await T.waitState((s) => s.t > 480, 'the run at 480 s');
  expect(offsetM(lost), `pushed off: ${offsetM(lost)} m`).toBeGreaterThan(10);
  expect(await T.call('open', `${link}&thrusters.allocation=optimal`)).toBe('');
  await T.call('speed', 100);
  await T.waitState((s) => s.t > 332, 'past the failure at 330 s, optimal');
  expect(await abeamKn(T), 'u1 off, optimal').toBe(600);
  const held = await T.waitState((s) => s.t > 480, 'the optimal run at 480 s');
  expect(offsetM(held), `held: ${offsetM(held)} m`).toBeLessThan(1);
});
