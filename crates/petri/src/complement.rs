//! Complementary places: the same behaviour without capacities.
//!
//! Structural results (siphons, traps, Commoner's condition) are stated for nets
//! whose only firing rule is "enough tokens in the input places"; a capacity is a
//! second rule they do not see. Adding, for each place `p` of capacity `K`, a
//! place `p'` with `K - M0(p)` tokens that holds the free room of `p` turns the
//! capacity into an ordinary input condition, so those results apply to the
//! capacity net as well. The reachable markings correspond one to one (`M(p') =
//! K - M(p)` always holds: `p + p'` is a P-invariant).

use crate::error::NetError;
use crate::net::Net;

impl Net {
    /// This net with every capacity replaced by a complementary place.
    ///
    /// For a place `p` of capacity `K` and a transition `t` with net effect
    /// `d = W+(p, t) - W-(p, t)` on `p`: an arc `p' -> t` of weight `d` when
    /// `d > 0` (there must be room for what `t` adds), an arc `t -> p'` of weight
    /// `-d` when `d < 0` (what `t` takes frees room). That is exactly this crate's
    /// capacity rule, `M(p) - W-(p, t) + W+(p, t) <= K`. The new place's id is
    /// `p`'s id followed by `_free` (more `_` added until unused); it comes after
    /// all existing places, so old place ids and indices stay valid.
    ///
    /// ```
    /// use petri::Net;
    /// let mut net = Net::new();
    /// let p = net.add_place("p", 0)?;
    /// net.set_place_capacity(p, Some(2))?;
    /// let t = net.add_transition("fill")?;
    /// net.add_arc_out(t, p, 1)?;
    /// let c = net.with_complementary_places()?;
    /// let free = c.place_id("p_free").ok_or("no p_free")?;
    /// assert_eq!(c.initial_marking().tokens(free), 2);
    /// assert_eq!(c.pre_weight(free, t), 1);
    /// assert_eq!(c.reachability(&c.initial_marking(), 10)?.len(), 3);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_complementary_places(&self) -> Result<Net, NetError> {
        let mut out = self.clone();
        let capped: Vec<_> = self
            .places()
            .filter_map(|(id, p)| p.capacity().map(|k| (id, p.id().to_string(), k)))
            .collect();
        for (p, pid, k) in capped {
            out.set_place_capacity(p, None)?;
            let mut name = format!("{pid}_free");
            while out.place_id(&name).is_some() || out.transition_id(&name).is_some() {
                name.push('_');
            }
            let initial = k.saturating_sub(self.initial_marking().tokens(p));
            let free = out.add_place(&name, initial)?;
            for (t, _) in self.transitions() {
                let d = i64::from(self.post_weight(p, t)) - i64::from(self.pre_weight(p, t));
                let w = u32::try_from(d.unsigned_abs()).unwrap_or(u32::MAX);
                if d > 0 {
                    out.add_arc_in(free, t, w)?;
                } else if d < 0 {
                    out.add_arc_out(t, free, w)?;
                }
            }
        }
        Ok(out)
    }
}
